//! `cindy lsp` — the language server's transport: JSON-RPC over stdin and
//! stdout (Content-Length framing, by `lsp-server`), the real file system as
//! the server's [`Workspace`], and the debounce: diagnostics are published
//! once the editor has sent nothing for [`QUIET`], so a burst of keystrokes
//! is checked once, against its last text.

use super::fs::DiskLoader;
use crate::lsp::{Server, Workspace};
use crate::source::{FileLoader, LoadError};
use crossbeam_channel::RecvTimeoutError;
use std::path::{Path, PathBuf};
use std::time::Duration;

/// How long the editor must be quiet before diagnostics are published.
const QUIET: Duration = Duration::from_millis(60);

/// Arguments of `cindy lsp` (none: it speaks over stdio).
#[derive(clap::Args, Debug)]
pub struct Args {}

/// The disk, as the server sees it.
struct Disk;

impl FileLoader for Disk {
    fn load(&self, path: &Path) -> Result<String, LoadError> {
        DiskLoader.load(path)
    }

    fn canonicalize(&self, path: &Path) -> Option<PathBuf> {
        DiskLoader.canonicalize(path)
    }
}

impl Workspace for Disk {
    fn list(&self, dir: &Path) -> Vec<PathBuf> {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return Vec::new();
        };
        let mut paths: Vec<PathBuf> = entries.filter_map(Result::ok).map(|e| e.path()).collect();
        paths.sort();
        paths
    }

    fn is_dir(&self, path: &Path) -> bool {
        path.is_dir()
    }
}

/// Runs the server until the editor sends `exit` or closes stdin.
pub fn run(_args: Args) -> u8 {
    let (connection, io_threads) = lsp_server::Connection::stdio();
    let mut server = Server::new(Box::new(Disk));
    let mut status = 1;
    loop {
        let message = if server.has_pending() {
            match connection.receiver.recv_timeout(QUIET) {
                Ok(message) => message,
                Err(RecvTimeoutError::Timeout) => {
                    for message in server.flush() {
                        if connection.sender.send(message).is_err() {
                            break;
                        }
                    }
                    continue;
                }
                Err(RecvTimeoutError::Disconnected) => break,
            }
        } else {
            match connection.receiver.recv() {
                Ok(message) => message,
                Err(_) => break,
            }
        };
        let outcome = server.handle(message);
        for message in outcome.messages {
            let _ = connection.sender.send(message);
        }
        if let Some(code) = outcome.exit {
            status = code;
            break;
        }
    }
    drop(connection);
    let _ = io_threads.join();
    status as u8
}
