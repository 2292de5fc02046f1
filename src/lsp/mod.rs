//! `cindy lsp`: a Language Server Protocol server for `.kb`, `.pddl`,
//! `.map` and `.scenario` files.
//!
//! The server is a value: [`Server::handle`] takes one JSON-RPC message and
//! returns the messages to send, and [`Server::flush`] publishes the
//! diagnostics of everything edited since the last flush. The transport
//! (`src/cli/lsp.rs`) owns stdio and decides when to flush: after the editor
//! has been quiet for a moment, so a burst of keystrokes is checked once.
//! Files come through a [`Workspace`] with the open documents laid over it
//! ([`workspace::Overlay`]).
//!
//! Every diagnostic comes from the checkers `cindy check` runs
//! (`syntax::kb::load` and `lint::check`, `syntax::pddl` and `pddl::lower`,
//! the map and scenario parsers); this module only converts spans to editor
//! positions ([`position`]) and indexes names ([`symbols`]).

mod convert;
mod features;
mod kb;
mod kb_symbols;
mod map;
mod pddl;
pub mod position;
mod symbols;
pub mod workspace;

pub use workspace::{MemoryWorkspace, Workspace};

use lsp_server::{ErrorCode, Message, Notification, Request, RequestId, Response};
use lsp_types::notification::{self as notif, Notification as _};
use lsp_types::request::{self as req, Request as _};
use lsp_types::{
    DidChangeTextDocumentParams, DidCloseTextDocumentParams, DidOpenTextDocumentParams,
    PublishDiagnosticsParams, Uri,
};
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use workspace::{Document, Documents, Overlay};

/// The file kinds the server knows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Language {
    Kb,
    Pddl,
    Map,
    Scenario,
}

impl Language {
    fn of(path: &Path) -> Option<Language> {
        match path.extension()?.to_str()? {
            "kb" => Some(Language::Kb),
            "pddl" => Some(Language::Pddl),
            "map" => Some(Language::Map),
            "scenario" => Some(Language::Scenario),
            _ => None,
        }
    }
}

/// What handling a message produced.
#[derive(Debug, Default)]
pub struct Outcome {
    /// Messages to send, in order.
    pub messages: Vec<Message>,
    /// `Some(status)` after `exit`: 0 if `shutdown` came first.
    pub exit: Option<i32>,
}

/// The server's state.
pub struct Server {
    workspace: Box<dyn Workspace + Send>,
    documents: Documents,
    kbs: BTreeMap<PathBuf, kb::KbState>,
    /// KB documents edited since their KB was last brought up to date.
    stale_kb: BTreeSet<PathBuf>,
    /// PDDL analyses of the current texts (cleared on any PDDL edit).
    pddl: BTreeMap<PathBuf, pddl::PddlUnit>,
    /// Documents whose diagnostics must be published.
    pending: BTreeSet<PathBuf>,
    /// What was last published per file, so only changes are sent.
    published: BTreeMap<PathBuf, Vec<lsp_types::Diagnostic>>,
    initialized: bool,
    shut_down: bool,
}

impl Server {
    /// A server over `workspace`.
    pub fn new(workspace: Box<dyn Workspace + Send>) -> Server {
        Server {
            workspace,
            documents: Documents::new(),
            kbs: BTreeMap::new(),
            stale_kb: BTreeSet::new(),
            pddl: BTreeMap::new(),
            pending: BTreeSet::new(),
            published: BTreeMap::new(),
            initialized: false,
            shut_down: false,
        }
    }

    /// Whether some diagnostics wait for [`Server::flush`].
    pub fn has_pending(&self) -> bool {
        !self.pending.is_empty()
    }

    /// Handles one message.
    pub fn handle(&mut self, message: Message) -> Outcome {
        let mut out = Outcome::default();
        match message {
            Message::Request(request) => {
                if let Some(response) = self.request(request) {
                    out.messages.push(Message::Response(response));
                }
            }
            Message::Notification(notification) => {
                if notification.method == notif::Exit::METHOD {
                    out.exit = Some(if self.shut_down { 0 } else { 1 });
                } else if self.initialized && !self.shut_down {
                    self.notification(notification, &mut out.messages);
                }
            }
            Message::Response(_) => {}
        }
        out
    }

    fn request(&mut self, request: Request) -> Option<Response> {
        let id = request.id.clone();
        if request.method == req::Initialize::METHOD {
            self.initialized = true;
            let result = lsp_types::InitializeResult {
                capabilities: features::capabilities(),
                server_info: Some(lsp_types::ServerInfo {
                    name: "cindy".into(),
                    version: Some(env!("CARGO_PKG_VERSION").into()),
                }),
            };
            return Some(Response::new_ok(id, result));
        }
        if !self.initialized {
            return Some(error(
                id,
                ErrorCode::ServerNotInitialized,
                "the server is not initialized yet",
            ));
        }
        if self.shut_down {
            return Some(error(
                id,
                ErrorCode::InvalidRequest,
                "the server is shutting down",
            ));
        }
        if request.method == req::Shutdown::METHOD {
            self.shut_down = true;
            return Some(Response::new_ok(id, ()));
        }
        Some(match features::dispatch(self, &request) {
            Ok(value) => Response::new_ok(id, value),
            Err(features::Failure::UnknownMethod) => error(
                id,
                ErrorCode::MethodNotFound,
                &format!("`{}` is not supported", request.method),
            ),
            Err(features::Failure::BadParams(message)) => {
                error(id, ErrorCode::InvalidParams, &message)
            }
        })
    }

    fn notification(&mut self, notification: Notification, out: &mut Vec<Message>) {
        match notification.method.as_str() {
            notif::DidOpenTextDocument::METHOD => {
                let Ok(params) =
                    serde_json::from_value::<DidOpenTextDocumentParams>(notification.params)
                else {
                    return;
                };
                let Some(path) = self.known_path(&params.text_document.uri) else {
                    return;
                };
                let document =
                    Document::new(params.text_document.text, params.text_document.version);
                self.documents.insert(path.clone(), document);
                self.edited(path);
            }
            notif::DidChangeTextDocument::METHOD => {
                let Ok(params) =
                    serde_json::from_value::<DidChangeTextDocumentParams>(notification.params)
                else {
                    return;
                };
                let Some(path) = self.known_path(&params.text_document.uri) else {
                    return;
                };
                let Some(document) = self.documents.get_mut(&path) else {
                    return;
                };
                for change in params.content_changes {
                    let text = match change.range {
                        Some(range) => {
                            let start = document.lines.offset(&document.text, range.start);
                            let end = document.lines.offset(&document.text, range.end).max(start);
                            let mut text = std::mem::take(&mut document.text);
                            text.replace_range(start..end, &change.text);
                            text
                        }
                        None => change.text,
                    };
                    document.set_text(text);
                }
                document.version = params.text_document.version;
                self.edited(path);
            }
            notif::DidCloseTextDocument::METHOD => {
                let Ok(params) =
                    serde_json::from_value::<DidCloseTextDocumentParams>(notification.params)
                else {
                    return;
                };
                let Some(path) = self.known_path(&params.text_document.uri) else {
                    return;
                };
                self.documents.remove(&path);
                self.edited(path.clone());
                if Language::of(&path) != Some(Language::Kb) {
                    // Only a KB's files are checked while closed.
                    self.pending.remove(&path);
                    self.publish(&path, Vec::new(), false, out);
                }
            }
            _ => {}
        }
    }

    /// The path of a `file://` URI of a kind the server knows.
    fn known_path(&self, uri: &Uri) -> Option<PathBuf> {
        let path = position::uri_to_path(uri)?;
        Language::of(&path).map(|_| path)
    }

    /// Records that the text of `path` changed.
    fn edited(&mut self, path: PathBuf) {
        match Language::of(&path) {
            Some(Language::Kb) => {
                self.stale_kb.insert(path.clone());
            }
            Some(Language::Pddl) => {
                self.pddl.clear();
                // Problems and domains check each other: recheck every open one.
                let open: Vec<PathBuf> = self
                    .documents
                    .keys()
                    .filter(|p| Language::of(p) == Some(Language::Pddl))
                    .cloned()
                    .collect();
                self.pending.extend(open);
            }
            _ => {}
        }
        self.pending.insert(path);
    }

    /// Publishes the diagnostics of every document edited since the last
    /// flush (for a KB file: of every file of its KB).
    pub fn flush(&mut self) -> Vec<Message> {
        let mut out = Vec::new();
        let pending = std::mem::take(&mut self.pending);
        let mut kb_roots = BTreeSet::new();
        for path in &pending {
            let path = path.clone();
            match Language::of(&path) {
                Some(Language::Kb) => {
                    kb_roots.insert(self.kb_root(&path));
                }
                Some(_) if self.documents.contains_key(&path) => {
                    let found = features::single_file_diagnostics(self, &path);
                    self.publish(&path, found, true, &mut out);
                }
                _ => {}
            }
        }
        for root in kb_roots {
            for (path, found) in features::kb_diagnostics(self, &root) {
                // An edited document always hears back; the KB's other files
                // only when what they show changes.
                let edited = pending.contains(&path) && self.documents.contains_key(&path);
                self.publish(&path, found, edited, &mut out);
            }
        }
        out
    }

    /// Sends the diagnostics of `path` when `always` or when they differ
    /// from what was last sent.
    fn publish(
        &mut self,
        path: &Path,
        diagnostics: Vec<lsp_types::Diagnostic>,
        always: bool,
        out: &mut Vec<Message>,
    ) {
        let previous = self.published.get(path).map_or(&[][..], Vec::as_slice);
        if !always && previous == diagnostics.as_slice() && self.published.contains_key(path) {
            return;
        }
        let version = self.documents.get(path).map(|d| d.version);
        let params = PublishDiagnosticsParams {
            uri: position::path_to_uri(path),
            diagnostics: diagnostics.clone(),
            version,
        };
        out.push(Message::Notification(Notification::new(
            notif::PublishDiagnostics::METHOD.to_string(),
            params,
        )));
        self.published.insert(path.to_path_buf(), diagnostics);
    }

    fn overlay(&self) -> Overlay<'_> {
        Overlay {
            documents: &self.documents,
            disk: &*self.workspace,
        }
    }

    /// The KB root of `path`: a loaded root that contains it, else found by
    /// looking at the directories.
    fn kb_root(&self, path: &Path) -> PathBuf {
        if let Some(root) = self
            .kbs
            .keys()
            .filter(|r| path.starts_with(r))
            .max_by_key(|r| r.components().count())
        {
            return root.clone();
        }
        kb::root_of(path, &self.overlay())
    }

    /// The KB `path` belongs to, loaded and up to date.
    fn kb_state(&mut self, path: &Path) -> &mut kb::KbState {
        let root = self.kb_root(path);
        let changed: Vec<PathBuf> = self
            .stale_kb
            .iter()
            .filter(|p| p.starts_with(&root))
            .cloned()
            .collect();
        for p in &changed {
            self.stale_kb.remove(p);
        }
        let overlay = Overlay {
            documents: &self.documents,
            disk: &*self.workspace,
        };
        match self.kbs.entry(root.clone()) {
            std::collections::btree_map::Entry::Occupied(entry) => {
                let state = entry.into_mut();
                if !changed.is_empty() {
                    state.refresh(&overlay, &changed);
                }
                state
            }
            std::collections::btree_map::Entry::Vacant(entry) => {
                entry.insert(kb::KbState::load(&root, &overlay))
            }
        }
    }

    /// The PDDL analysis of `path`.
    fn pddl_unit(&mut self, path: &Path) -> Option<&pddl::PddlUnit> {
        if !self.pddl.contains_key(path) {
            let unit = pddl::analyse(path, &self.overlay())?;
            self.pddl.insert(path.to_path_buf(), unit);
        }
        self.pddl.get(path)
    }
}

fn error(id: RequestId, code: ErrorCode, message: &str) -> Response {
    Response::new_err(id, code as i32, message.to_string())
}
