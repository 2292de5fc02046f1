//! `cindy lsp` as an editor sees it: the binary started as a process,
//! JSON-RPC with Content-Length framing over its stdin and stdout.

use serde_json::{Value, json};
use std::io::{BufRead, BufReader, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{Receiver, RecvTimeoutError, channel};
use std::time::{Duration, Instant};

/// Longest wait for one answer: generous for a loaded CI machine, but bounded.
const WAIT: Duration = Duration::from_secs(30);

struct Client {
    child: Child,
    stdin: ChildStdin,
    incoming: Receiver<Value>,
    next_id: i64,
    /// Notifications received while waiting for a response.
    notifications: Vec<Value>,
}

fn read_frame(reader: &mut impl BufRead) -> Option<Value> {
    let mut length = None;
    loop {
        let mut line = String::new();
        if reader.read_line(&mut line).ok()? == 0 {
            return None;
        }
        let line = line.trim_end();
        if line.is_empty() {
            break;
        }
        if let Some(n) = line.strip_prefix("Content-Length: ") {
            length = n.parse().ok();
        }
    }
    let mut body = vec![0; length?];
    reader.read_exact(&mut body).ok()?;
    serde_json::from_slice(&body).ok()
}

impl Client {
    fn start() -> Client {
        let mut child = Command::new(env!("CARGO_BIN_EXE_cindy"))
            .arg("lsp")
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("cindy lsp starts");
        let stdin = child.stdin.take().unwrap();
        let stdout = child.stdout.take().unwrap();
        let (send, incoming) = channel();
        std::thread::spawn(move || {
            let mut reader = BufReader::new(stdout);
            while let Some(message) = read_frame(&mut reader) {
                if send.send(message).is_err() {
                    break;
                }
            }
        });
        Client {
            child,
            stdin,
            incoming,
            next_id: 1,
            notifications: Vec::new(),
        }
    }

    fn send(&mut self, message: Value) {
        let body = message.to_string();
        write!(self.stdin, "Content-Length: {}\r\n\r\n{body}", body.len()).unwrap();
        self.stdin.flush().unwrap();
    }

    fn notify(&mut self, method: &str, params: Value) {
        self.send(json!({"jsonrpc": "2.0", "method": method, "params": params}));
    }

    fn receive(&mut self, deadline: Instant) -> Value {
        let left = deadline.saturating_duration_since(Instant::now());
        match self.incoming.recv_timeout(left) {
            Ok(message) => message,
            Err(RecvTimeoutError::Timeout) => panic!("no message from the server within {WAIT:?}"),
            Err(RecvTimeoutError::Disconnected) => panic!("the server closed its output"),
        }
    }

    /// Sends a request and returns its response (the whole message).
    fn request(&mut self, method: &str, params: Value) -> Value {
        let id = self.next_id;
        self.next_id += 1;
        self.send(json!({"jsonrpc": "2.0", "id": id, "method": method, "params": params}));
        let deadline = Instant::now() + WAIT;
        loop {
            let message = self.receive(deadline);
            if message.get("id") == Some(&json!(id)) {
                return message;
            }
            self.notifications.push(message);
        }
    }

    /// The result of a request, which must not be an error.
    fn result(&mut self, method: &str, params: Value) -> Value {
        let response = self.request(method, params);
        assert!(response.get("error").is_none(), "{method}: {response}");
        response["result"].clone()
    }

    /// The next diagnostics published for `uri`.
    fn diagnostics(&mut self, uri: &str) -> Vec<Value> {
        if let Some(i) = self.notifications.iter().position(|n| {
            n["method"] == "textDocument/publishDiagnostics" && n["params"]["uri"] == uri
        }) {
            let n = self.notifications.remove(i);
            return n["params"]["diagnostics"].as_array().unwrap().clone();
        }
        let deadline = Instant::now() + WAIT;
        loop {
            let message = self.receive(deadline);
            if message["method"] == "textDocument/publishDiagnostics"
                && message["params"]["uri"] == uri
            {
                return message["params"]["diagnostics"].as_array().unwrap().clone();
            }
            self.notifications.push(message);
        }
    }

    fn initialize(&mut self) -> Value {
        let result = self.result("initialize", json!({"capabilities": {}}));
        self.notify("initialized", json!({}));
        result
    }

    fn open(&mut self, uri: &str, language: &str, text: &str) {
        self.notify(
            "textDocument/didOpen",
            json!({"textDocument": {"uri": uri, "languageId": language, "version": 1, "text": text}}),
        );
    }

    fn change(&mut self, uri: &str, version: i32, changes: Value) {
        self.notify(
            "textDocument/didChange",
            json!({"textDocument": {"uri": uri, "version": version}, "contentChanges": changes}),
        );
    }

    /// `shutdown` then `exit`; returns the exit status.
    fn stop(mut self) -> i32 {
        let response = self.request("shutdown", Value::Null);
        assert!(response.get("error").is_none(), "{response}");
        self.notify("exit", Value::Null);
        let deadline = Instant::now() + WAIT;
        loop {
            if let Some(status) = self.child.try_wait().unwrap() {
                return status.code().unwrap_or(-1);
            }
            assert!(Instant::now() < deadline, "the server did not exit");
            std::thread::sleep(Duration::from_millis(10));
        }
    }
}

/// A fresh directory for one test's files.
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("lsp")
        .join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn uri(path: &Path) -> String {
    format!("file://{}", path.display())
}

fn at(uri: &str, line: u32, character: u32) -> Value {
    json!({"textDocument": {"uri": uri}, "position": {"line": line, "character": character}})
}

/// Diagnostics without the machine's paths, for snapshots.
fn portable(diagnostics: &[Value], dir: &Path) -> Value {
    let text = serde_json::to_string(diagnostics).unwrap();
    serde_json::from_str(
        &text
            .replace(&format!("file://{}", dir.display()), "file://DIR")
            .replace(&dir.display().to_string(), "DIR"),
    )
    .unwrap()
}

#[test]
fn kb_diagnostics_follow_edits_and_requests_answer() {
    let dir = scratch("kb");
    std::fs::write(
        dir.join("facts.kb"),
        "robot(cindy).\nneeds(cindy, medkit).\n",
    )
    .unwrap();
    let main = dir.join("main.kb");
    let text = "include \"facts.kb\".\n\n% é😀 before the error\nhelper [0.7]: robot(R), nedds(R, X) => wants(R, X).\n";
    std::fs::write(&main, text).unwrap();
    let main_uri = uri(&main);
    let mut client = Client::start();
    let init = client.initialize();
    for capability in [
        "hoverProvider",
        "definitionProvider",
        "referencesProvider",
        "completionProvider",
        "documentSymbolProvider",
        "documentFormattingProvider",
        "codeActionProvider",
    ] {
        assert!(
            init["capabilities"].get(capability).is_some(),
            "{capability}: {init}"
        );
    }
    client.open(&main_uri, "cindy-kb", text);
    let found = client.diagnostics(&main_uri);
    insta::assert_json_snapshot!("kb_misspelt_predicate", portable(&found, &dir));
    assert_eq!(found[0]["code"], "W0205");
    // `nedds` on line 3 starts after `helper [0.7]: robot(R), ` (24 UTF-16 units).
    assert_eq!(
        found[0]["range"]["start"],
        json!({"line": 3, "character": 24})
    );

    // The quick fix is the suggested name.
    let actions = client.result(
        "textDocument/codeAction",
        json!({"textDocument": {"uri": main_uri}, "range": found[0]["range"], "context": {"diagnostics": found}}),
    );
    assert_eq!(actions[0]["title"], "replace with `needs`");
    let edit = &actions[0]["edit"]["changes"][&main_uri][0];
    assert_eq!(edit["newText"], "needs");
    assert_eq!(
        edit["range"],
        json!({"start": {"line": 3, "character": 24}, "end": {"line": 3, "character": 29}})
    );

    // Apply it as the editor would: an incremental change.
    client.change(
        &main_uri,
        2,
        json!([{"range": edit["range"], "text": "needs"}]),
    );
    assert_eq!(client.diagnostics(&main_uri), Vec::<Value>::new());

    // Definition of `needs` is the fact in facts.kb.
    let definition = client.result("textDocument/definition", at(&main_uri, 3, 26));
    assert_eq!(definition[0]["uri"], uri(&dir.join("facts.kb")));
    assert_eq!(
        definition[0]["range"]["start"],
        json!({"line": 1, "character": 0})
    );
    // The include's path leads to the file.
    let include = client.result("textDocument/definition", at(&main_uri, 0, 11));
    assert_eq!(include["uri"], uri(&dir.join("facts.kb")));

    // References of `robot`: the fact and the condition.
    let references = client.result(
        "textDocument/references",
        json!({"textDocument": {"uri": main_uri}, "position": {"line": 3, "character": 15}, "context": {"includeDeclaration": true}}),
    );
    assert_eq!(references.as_array().unwrap().len(), 2, "{references}");

    // Hovers: a predicate's arity and who produces and uses it; a rule's
    // confidence and stratum.
    let hover = client.result("textDocument/hover", at(&main_uri, 3, 26));
    let shown = hover["contents"]["value"].as_str().unwrap();
    assert!(shown.contains("`needs/2` — 2 arguments"), "{shown}");
    assert!(
        shown.contains("produced by (1):\n- fact needs(cindy, medkit) (facts.kb:2)"),
        "{shown}"
    );
    assert!(
        shown.contains("used by (1):\n- rule `helper` (main.kb:4)"),
        "{shown}"
    );
    let hover = client.result("textDocument/hover", at(&main_uri, 3, 2));
    let shown = hover["contents"]["value"].as_str().unwrap();
    assert!(shown.contains("confidence: [0.7]"), "{shown}");
    assert!(shown.contains("stratum: 0"), "{shown}");

    // Completion after `ro`.
    client.change(&main_uri, 3, json!([{"range": {"start": {"line": 4, "character": 0}, "end": {"line": 4, "character": 0}}, "text": "x: ro"}]));
    let completion = client.result("textDocument/completion", at(&main_uri, 4, 5));
    let labels: Vec<&str> = completion["items"]
        .as_array()
        .unwrap()
        .iter()
        .map(|i| i["label"].as_str().unwrap())
        .collect();
    assert_eq!(labels, ["robot"]);

    // An include of a file that exists only in the editor.
    let extra = dir.join("extra.kb");
    client.open(&uri(&extra), "cindy-kb", "wants(cindy, medkit).\n");
    let unsaved = "include \"facts.kb\".\ninclude \"extra.kb\".\ngood:   robot(R),wants(R, X) => glad(R, X).\n";
    client.change(&main_uri, 4, json!([{"text": unsaved}]));
    assert_eq!(client.diagnostics(&main_uri), Vec::<Value>::new());

    // Formatting through `cindy fmt`.
    let edits = client.result(
        "textDocument/formatting",
        json!({"textDocument": {"uri": main_uri}, "options": {"tabSize": 4, "insertSpaces": true}}),
    );
    assert_eq!(
        edits[0]["newText"],
        "include \"facts.kb\".\ninclude \"extra.kb\".\ngood: robot(R), wants(R, X) => glad(R, X).\n"
    );

    // Document symbols: the rule.
    let symbols = client.result(
        "textDocument/documentSymbol",
        json!({"textDocument": {"uri": main_uri}}),
    );
    assert_eq!(symbols[0]["name"], "good");
    assert_eq!(client.stop(), 0);
}

const DOMAIN: &str = "(define (domain tiny)
  (:requirements :typing :durative-actions)
  (:types robot place - object)
  (:predicates (at ?r - robot ?p - place) (linked ?a ?b - place))
  (:durative-action move
    :parameters (?r - robot ?from ?to - place)
    :duration (= ?duration 4)
    :condition (and (at start (at ?r ?from)) (over all (linked ?from ?to)))
    :effect (and (at start (not (at ?r ?from))) (at end (at ?r ?to)))))
";

#[test]
fn pddl_problem_with_its_domain() {
    let dir = scratch("pddl");
    std::fs::write(dir.join("domain.pddl"), DOMAIN).unwrap();
    let problem = dir.join("p1.pddl");
    let text = "(define (problem p1) (:domain tiny)\n  (:objects r1 - robot hall room - place)\n  (:init (at r1 hall) (linked hall room))\n  (:goal (at r1 rooom)))\n";
    std::fs::write(&problem, text).unwrap();
    let problem_uri = uri(&problem);
    let mut client = Client::start();
    client.initialize();
    client.open(&problem_uri, "pddl", text);
    let found = client.diagnostics(&problem_uri);
    insta::assert_json_snapshot!("pddl_undefined_object", portable(&found, &dir));
    let actions = client.result(
        "textDocument/codeAction",
        json!({"textDocument": {"uri": problem_uri}, "range": found[0]["range"], "context": {"diagnostics": found}}),
    );
    assert_eq!(
        actions[0]["edit"]["changes"][&problem_uri][0]["newText"],
        "room"
    );
    client.change(
        &problem_uri,
        2,
        json!([{"text": text.replace("rooom", "room")}]),
    );
    assert_eq!(client.diagnostics(&problem_uri), Vec::<Value>::new());

    // Definition of the type `robot` is in the domain; of `hall`, the object.
    let definition = client.result("textDocument/definition", at(&problem_uri, 1, 18));
    assert_eq!(definition[0]["uri"], uri(&dir.join("domain.pddl")));
    let definition = client.result("textDocument/definition", at(&problem_uri, 2, 16));
    assert_eq!(
        definition[0]["range"]["start"],
        json!({"line": 1, "character": 23})
    );

    // Hover on the action in the domain: parameters and duration.
    let domain_uri = uri(&dir.join("domain.pddl"));
    client.open(&domain_uri, "pddl", DOMAIN);
    let hover = client.result("textDocument/hover", at(&domain_uri, 4, 22));
    let shown = hover["contents"]["value"].as_str().unwrap();
    assert!(
        shown.contains("parameters: `?r - robot ?from - place ?to - place`"),
        "{shown}"
    );
    assert!(shown.contains("duration: `(= ?duration 4)`"), "{shown}");
    let completion = client.result("textDocument/completion", at(&problem_uri, 2, 13));
    let labels: Vec<&str> = completion["items"]
        .as_array()
        .unwrap()
        .iter()
        .map(|i| i["label"].as_str().unwrap())
        .collect();
    assert!(
        labels.contains(&"robot") && labels.contains(&"r1") && labels.contains(&"room"),
        "{labels:?}"
    );
    let symbols = client.result(
        "textDocument/documentSymbol",
        json!({"textDocument": {"uri": domain_uri}}),
    );
    assert!(
        symbols
            .as_array()
            .unwrap()
            .iter()
            .any(|s| s["name"] == "move"),
        "{symbols}"
    );
    assert_eq!(client.stop(), 0);
}

#[test]
fn a_map_and_the_order_of_messages() {
    let dir = scratch("map");
    let map = dir.join("a.map");
    let map_uri = uri(&map);
    let mut client = Client::start();
    // Before `initialize`, requests are refused.
    let early = client.request("textDocument/hover", at(&map_uri, 0, 0));
    assert_eq!(early["error"]["code"], -32002);
    client.initialize();
    client.open(&map_uri, "cindy-map", "bogus line\n");
    let found = client.diagnostics(&map_uri);
    assert!(!found.is_empty());
    assert!(
        found
            .iter()
            .all(|d| d["source"] == "cindy" && d["code"].as_str().unwrap().starts_with('E')),
        "{found:?}"
    );
    let unknown = client.request("workspace/noSuchThing", json!({}));
    assert_eq!(unknown["error"]["code"], -32601);
    assert_eq!(client.stop(), 0);
}
