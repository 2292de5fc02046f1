//! Random typing never breaks the language server: every intermediate text
//! (insertions and deletions of characters and of fragments of real KB, PDDL
//! and map text, at random places, through full and incremental changes with
//! positions that may lie past a line's end) gets well-formed answers to
//! every request and publishes diagnostics, without a panic or a hang.

use cindy::lsp::{MemoryWorkspace, Server};
use lsp_server::{Message, Notification, Request, RequestId};
use proptest::prelude::*;
use serde_json::{Value, json};
use std::path::PathBuf;

const KB: &str = include_str!("../../kb/beliefs.kb");
const DIALOGUE: &str = include_str!("../../kb/dialogue.kb");
const PDDL: &str = include_str!("../../domains/usar/domain.pddl");
const MAP: &str = include_str!("../../domains/usar/maps/s4-faulted.map");

/// Pieces typed in: characters that open and close things, multi-byte
/// characters, and fragments of real text.
fn fragment() -> impl Strategy<Value = String> {
    let pieces = prop_oneof![
        Just("(".to_string()),
        Just(")".to_string()),
        Just("\"".to_string()),
        Just("%".to_string()),
        Just(".".to_string()),
        Just(",".to_string()),
        Just(" => ".to_string()),
        Just("\n".to_string()),
        Just("é".to_string()),
        Just("😀".to_string()),
        Just("section ".to_string()),
        Just("{".to_string()),
        Just("include \"".to_string()),
        Just("[0.".to_string()),
        Just("not ".to_string()),
        Just("?x".to_string()),
        Just("(:action ".to_string()),
        Just("\r\n".to_string()),
    ];
    let real =
        (0usize..4, any::<prop::sample::Index>(), 1usize..40).prop_map(|(which, at, len)| {
            let text = [KB, DIALOGUE, PDDL, MAP][which];
            let chars: Vec<char> = text.chars().collect();
            let start = at.index(chars.len());
            chars[start..(start + len).min(chars.len())]
                .iter()
                .collect()
        });
    prop_oneof![pieces, real]
}

#[derive(Clone, Debug)]
enum Edit {
    Insert {
        at: prop::sample::Index,
        text: String,
    },
    Delete {
        at: prop::sample::Index,
        len: usize,
    },
    /// An incremental change at a raw position (maybe past the line's end).
    Raw {
        line: u32,
        character: u32,
        len: u32,
        text: String,
    },
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (any::<prop::sample::Index>(), fragment()).prop_map(|(at, text)| Edit::Insert { at, text }),
        (any::<prop::sample::Index>(), 1usize..30).prop_map(|(at, len)| Edit::Delete { at, len }),
        (0u32..60, 0u32..90, 0u32..5, fragment()).prop_map(|(line, character, len, text)| {
            Edit::Raw {
                line,
                character,
                len,
                text,
            }
        }),
    ]
}

struct Session {
    server: Server,
    next: i32,
}

impl Session {
    fn request(&mut self, method: &str, params: Value) {
        self.next += 1;
        let id = RequestId::from(self.next);
        let out = self.server.handle(Message::Request(Request::new(
            id.clone(),
            method.to_string(),
            params,
        )));
        assert_eq!(out.messages.len(), 1, "{method}");
        let Message::Response(response) = &out.messages[0] else {
            panic!("{method}: not a response")
        };
        assert_eq!(response.id, id);
        assert!(
            response.response_result.is_ok(),
            "{method}: {:?}",
            response.response_result
        );
    }

    fn notify(&mut self, method: &str, params: Value) {
        let out = self.server.handle(Message::Notification(Notification::new(
            method.to_string(),
            params,
        )));
        assert!(out.messages.is_empty() && out.exit.is_none());
    }
}

/// The character offset → (line, UTF-16 column) of `text`.
fn position(text: &str, chars: usize) -> Value {
    let before: String = text.chars().take(chars).collect();
    let line = before.matches('\n').count();
    let column: usize = before
        .rsplit('\n')
        .next()
        .unwrap_or("")
        .chars()
        .map(char::len_utf16)
        .sum();
    json!({"line": line, "character": column})
}

fn run(start: &str, file: &str, edits: Vec<Edit>, probes: Vec<(u8, prop::sample::Index)>) {
    let dir = PathBuf::from("/work/edit");
    let mut workspace = MemoryWorkspace::default();
    workspace.files.insert(dir.join("other.kb"), KB.to_string());
    workspace
        .files
        .insert(dir.join("domain.pddl"), PDDL.to_string());
    let path = dir.join(file);
    let uri = format!("file://{}", path.display());
    let mut session = Session {
        server: Server::new(Box::new(workspace)),
        next: 0,
    };
    session.request("initialize", json!({"capabilities": {}}));
    session.notify(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": uri, "languageId": "x", "version": 1, "text": start}}),
    );
    let mut text = start.to_string();
    for (version, (edit, (kind, at))) in edits
        .into_iter()
        .zip(probes.into_iter().cycle())
        .enumerate()
    {
        let count = text.chars().count();
        let change = match edit {
            Edit::Insert { at, text: piece } => {
                let i = at.index(count + 1);
                let p = position(&text, i);
                let byte = text.char_indices().nth(i).map_or(text.len(), |(b, _)| b);
                text.insert_str(byte, &piece);
                json!({"range": {"start": p, "end": p}, "text": piece})
            }
            Edit::Delete { at, len } => {
                let i = at.index(count + 1);
                let j = (i + len).min(count);
                let (a, b) = (position(&text, i), position(&text, j));
                let chars: Vec<char> = text.chars().collect();
                text = chars[..i].iter().chain(&chars[j..]).collect();
                json!({"range": {"start": a, "end": b}, "text": ""})
            }
            Edit::Raw {
                line,
                character,
                len,
                text: piece,
            } => {
                // The server clamps; the test does not track this text, so
                // it resyncs with a full change next.
                json!({"range": {"start": {"line": line, "character": character}, "end": {"line": line, "character": character + len}}, "text": piece})
            }
        };
        session.notify("textDocument/didChange", json!({"textDocument": {"uri": uri, "version": version as i32 + 2}, "contentChanges": [change]}));
        if version % 3 == 0 {
            // Resync the test's copy: a full change.
            session.notify("textDocument/didChange", json!({"textDocument": {"uri": uri, "version": version as i32 + 2}, "contentChanges": [{"text": text}]}));
        }
        let p = position(&text, at.index(text.chars().count() + 1));
        let doc = json!({"uri": uri});
        match kind % 7 {
            0 => session.request("textDocument/hover", json!({"textDocument": doc, "position": p})),
            1 => session.request("textDocument/definition", json!({"textDocument": doc, "position": p})),
            2 => session.request("textDocument/completion", json!({"textDocument": doc, "position": p})),
            3 => session.request("textDocument/references", json!({"textDocument": doc, "position": p, "context": {"includeDeclaration": true}})),
            4 => session.request("textDocument/documentSymbol", json!({"textDocument": doc})),
            5 => session.request("textDocument/formatting", json!({"textDocument": doc, "options": {"tabSize": 2, "insertSpaces": true}})),
            _ => session.request("textDocument/codeAction", json!({"textDocument": doc, "range": {"start": p, "end": p}, "context": {"diagnostics": []}})),
        }
        if version % 2 == 0 {
            let published = session.server.flush();
            assert!(published.iter().all(|m| matches!(m, Message::Notification(n) if n.method == "textDocument/publishDiagnostics")));
        }
    }
    session.request("shutdown", Value::Null);
    let out = session
        .server
        .handle(Message::Notification(Notification::new(
            "exit".into(),
            Value::Null,
        )));
    assert_eq!(out.exit, Some(0));
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn kb_edits_never_break_the_server(edits in prop::collection::vec(edit(), 1..24), probes in prop::collection::vec((any::<u8>(), any::<prop::sample::Index>()), 1..8)) {
        run(KB, "main.kb", edits, probes);
    }

    #[test]
    fn pddl_edits_never_break_the_server(edits in prop::collection::vec(edit(), 1..16), probes in prop::collection::vec((any::<u8>(), any::<prop::sample::Index>()), 1..8)) {
        run(PDDL, "p.pddl", edits, probes);
    }

    #[test]
    fn map_edits_never_break_the_server(edits in prop::collection::vec(edit(), 1..16), probes in prop::collection::vec((any::<u8>(), any::<prop::sample::Index>()), 1..8)) {
        run(MAP, "m.map", edits, probes);
    }
}
