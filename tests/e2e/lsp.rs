//! `srmc lsp` spoken to as an editor does, over its standard input and
//! output: diagnostics as a file is opened and edited, a used vocabulary
//! open in the editor, hover, completion, formatting, errors for what it
//! cannot do, a clean shutdown, and no panic on garbage.

use std::io::{BufRead, BufReader, Write};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{Receiver, channel};
use std::time::Duration;

use serde_json::{Value, json};

use crate::util::{srmc, stderr, temp_dir};

/// An editor's end of the connection.
struct Client {
    child: Child,
    stdin: ChildStdin,
    messages: Receiver<Value>,
    next_id: i64,
}

impl Client {
    fn start() -> Client {
        let mut child = Command::new(env!("CARGO_BIN_EXE_srmc"))
            .args(["lsp", "--stdio"])
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("srmc starts");
        let stdin = child.stdin.take().unwrap();
        let mut stdout = BufReader::new(child.stdout.take().unwrap());
        let (send, messages) = channel();
        std::thread::spawn(move || {
            while let Some(message) = read_message(&mut stdout) {
                if send.send(message).is_err() {
                    break;
                }
            }
        });
        Client {
            child,
            stdin,
            messages,
            next_id: 1,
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

    /// Sends a request and returns its response, keeping notifications
    /// that come before it out of the way.
    fn request(&mut self, method: &str, params: Value) -> Value {
        let id = self.next_id;
        self.next_id += 1;
        self.send(json!({"jsonrpc": "2.0", "id": id, "method": method, "params": params}));
        loop {
            let message = self.receive();
            if message["id"] == json!(id) {
                return message;
            }
        }
    }

    fn receive(&self) -> Value {
        self.messages
            .recv_timeout(Duration::from_secs(20))
            .expect("srmc lsp answers within 20 s")
    }

    /// The next diagnostics published for `uri`.
    fn diagnostics(&self, uri: &str) -> Vec<Value> {
        loop {
            let message = self.receive();
            if message["method"] == "textDocument/publishDiagnostics"
                && message["params"]["uri"] == uri
            {
                return message["params"]["diagnostics"].as_array().unwrap().clone();
            }
        }
    }
}

/// One message in the protocol's framing; `None` at the end of the stream.
fn read_message(r: &mut impl BufRead) -> Option<Value> {
    let mut length = None;
    loop {
        let mut line = String::new();
        if r.read_line(&mut line).ok()? == 0 {
            return None;
        }
        let line = line.trim_end();
        if line.is_empty() {
            break;
        }
        if let Some(n) = line.strip_prefix("Content-Length: ") {
            length = n.parse::<usize>().ok();
        }
    }
    let mut body = vec![0; length?];
    r.read_exact(&mut body).ok()?;
    serde_json::from_slice(&body).ok()
}

fn initialize(client: &mut Client) -> Value {
    initialize_in(client, Value::Null)
}

/// Initializes a session with `folders` as the workspace's (null: none).
fn initialize_in(client: &mut Client, folders: Value) -> Value {
    let response = client.request(
        "initialize",
        json!({"processId": null, "rootUri": null, "workspaceFolders": folders, "capabilities": {
            "general": {"positionEncodings": ["utf-16"]}
        }}),
    );
    client.notify("initialized", json!({}));
    response
}

fn open(client: &mut Client, uri: &str, text: &str) {
    client.notify(
        "textDocument/didOpen",
        json!({"textDocument": {"uri": uri, "languageId": "srm", "version": 1, "text": text}}),
    );
}

fn at(uri: &str, line: u32, character: u32) -> Value {
    json!({"textDocument": {"uri": uri}, "position": {"line": line, "character": character}})
}

const BROKEN: &str =
    "RULE Go (strength = 0.8)\nIF Stal = true\nTHEN Action = MoveStraight (Speed = 0.5)\n";

#[test]
fn an_editor_sees_diagnostics_hovers_completes_and_formats() {
    let dir = temp_dir("lsp");
    let path = dir.join("rules.srm");
    let uri = format!("file://{}", path.display());
    let mut client = Client::start();
    let init = initialize(&mut client);
    let caps = &init["result"]["capabilities"];
    assert_eq!(caps["positionEncoding"], "utf-16");
    assert_eq!(caps["hoverProvider"], true);
    assert_eq!(caps["documentFormattingProvider"], true);
    assert_eq!(init["result"]["serverInfo"]["name"], "srmc");

    // An unknown sensor: the checker's code and did-you-mean, where it is.
    open(&mut client, &uri, BROKEN);
    let diags = client.diagnostics(&uri);
    assert_eq!(diags.len(), 1, "{diags:?}");
    assert_eq!(diags[0]["code"], "E201");
    assert_eq!(diags[0]["severity"], 1);
    assert_eq!(diags[0]["source"], "srmc");
    assert_eq!(
        diags[0]["range"]["start"],
        json!({"line": 1, "character": 3})
    );
    assert_eq!(diags[0]["range"]["end"], json!({"line": 1, "character": 7}));
    assert!(
        diags[0]["message"].as_str().unwrap().contains("Stall"),
        "{diags:?}"
    );
    let fixes = client.request(
        "textDocument/codeAction",
        json!({"textDocument": {"uri": uri}, "range": diags[0]["range"],
               "context": {"diagnostics": diags}}),
    );
    let fix = &fixes["result"][0];
    assert_eq!(fix["title"], "Write `Stall`");
    assert_eq!(fix["kind"], "quickfix");
    assert_eq!(fix["edit"]["changes"][&uri][0]["newText"], "Stall");
    assert_eq!(fix["edit"]["changes"][&uri][0]["range"], diags[0]["range"]);
    let elsewhere = client.request(
        "textDocument/codeAction",
        json!({"textDocument": {"uri": uri}, "range": {"start": {"line": 2, "character": 0},
               "end": {"line": 2, "character": 4}}, "context": {"diagnostics": []}}),
    );
    assert_eq!(elsewhere["result"], json!([]));

    // Fixed, laid out badly: no diagnostics; formatting gives `srmc fmt`'s text.
    let fixed = BROKEN.replace("Stal ", "Stall ");
    client.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": uri, "version": 2}, "contentChanges": [{"text": fixed}]}),
    );
    assert_eq!(client.diagnostics(&uri), Vec::<Value>::new());
    let edits = client.request(
        "textDocument/formatting",
        json!({
            "textDocument": {"uri": uri}, "options": {"tabSize": 4, "insertSpaces": true}
        }),
    );
    let formatted = edits["result"][0]["newText"].as_str().unwrap();
    assert_eq!(
        formatted,
        crate::util::stdout(&srmc(&["fmt", "-"], Some(&fixed)))
    );
    assert_eq!(
        edits["result"][0]["range"]["start"],
        json!({"line": 0, "character": 0})
    );

    // Hover on `Stall` (line 1) and on the action (line 2).
    let hover = client.request("textDocument/hover", at(&uri, 1, 4));
    let text = hover["result"]["contents"]["value"].as_str().unwrap();
    assert!(text.contains("SENSOR Stall : bool"), "{text}");
    assert!(text.contains("blocked by a collision"), "{text}");
    assert_eq!(
        hover["result"]["range"]["start"],
        json!({"line": 1, "character": 3})
    );
    let hover = client.request("textDocument/hover", at(&uri, 2, 17));
    let text = hover["result"]["contents"]["value"].as_str().unwrap();
    assert!(
        text.contains("ACTION MoveStraight (Speed : real [0, 0.7] m/s)"),
        "{text}"
    );
    let nothing = client.request("textDocument/hover", at(&uri, 0, 21));
    assert_eq!(nothing["result"], Value::Null);

    // `Stall` is declared in the standard vocabulary's file (srmc runs
    // beside its source tree here).
    let found = client.request("textDocument/definition", at(&uri, 1, 4));
    let target = found["result"]["uri"].as_str().unwrap();
    assert!(target.ends_with("/stdlib/pioneer3at.srm"), "{found}");
    let line = found["result"]["range"]["start"]["line"].as_u64().unwrap() as usize;
    let standard =
        std::fs::read_to_string(crate::util::root().join("stdlib/pioneer3at.srm")).unwrap();
    assert!(
        standard
            .lines()
            .nth(line)
            .unwrap()
            .starts_with("SENSOR Stall")
    );

    // The outline: the rule, its strength and action.
    let symbols = client.request(
        "textDocument/documentSymbol",
        json!({"textDocument": {"uri": uri}}),
    );
    assert_eq!(symbols["result"][0]["name"], "Go");
    assert_eq!(symbols["result"][0]["detail"], "0.8 → MoveStraight");
    assert_eq!(
        symbols["result"][0]["selectionRange"]["start"],
        json!({"line": 0, "character": 5})
    );

    // Colours: the legend says what the indexes mean; `Stall` (line 1,
    // column 3, 5 long) is a variable.
    let legend = &caps["semanticTokensProvider"]["legend"]["tokenTypes"];
    let tokens = client.request(
        "textDocument/semanticTokens/full",
        json!({"textDocument": {"uri": uri}}),
    );
    let data: Vec<u64> = tokens["result"]["data"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap())
        .collect();
    let (mut line, mut column, mut stall) = (0, 0, None);
    for t in data.chunks(5) {
        line += t[0];
        column = if t[0] == 0 { column + t[1] } else { t[1] };
        if (line, column, t[2]) == (1, 3, 5) {
            stall = Some(legend[t[3] as usize].clone());
        }
    }
    assert_eq!(stall, Some(json!("variable")), "{data:?}");

    // Completion of the action's name and of its parameters.
    let action_at = fixed.lines().nth(2).unwrap().find("MoveStraight").unwrap() as u32;
    let items = client.request("textDocument/completion", at(&uri, 2, action_at + 2));
    let labels: Vec<&str> = items["result"]
        .as_array()
        .unwrap()
        .iter()
        .map(|i| i["label"].as_str().unwrap())
        .collect();
    assert!(
        labels.contains(&"MoveStraight") && labels.contains(&"TurnLeft"),
        "{labels:?}"
    );

    // A file that does not parse is not formatted: an error, not an edit.
    client.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": uri, "version": 3}, "contentChanges": [{"text": "RULE ("}]}),
    );
    assert!(!client.diagnostics(&uri).is_empty());
    let refused = client.request(
        "textDocument/formatting",
        json!({
            "textDocument": {"uri": uri}, "options": {"tabSize": 4, "insertSpaces": true}
        }),
    );
    assert_eq!(refused["error"]["code"], -32803, "{refused}");

    // What it does not do, and files it was not given, are errors.
    let unknown = client.request("textDocument/signatureHelp", at(&uri, 0, 0));
    assert_eq!(unknown["error"]["code"], -32601);
    let unopened = client.request("textDocument/hover", at("file:///nowhere.srm", 0, 0));
    assert_eq!(unopened["error"]["code"], -32602);

    let shutdown = client.request("shutdown", Value::Null);
    assert_eq!(shutdown["result"], Value::Null);
    client.notify("exit", Value::Null);
    let status = client.child.wait().unwrap();
    assert!(status.success(), "{status}");
}

#[test]
fn editing_an_open_vocabulary_rechecks_the_rules_using_it() {
    let dir = temp_dir("lsp-vocab");
    let vocab = "PLATFORM Mine\nSENSOR Bumped : bool // the bumper is pressed\nACTION Stop\n";
    std::fs::write(dir.join("mine.srm"), vocab).unwrap();
    let vocab_uri = format!("file://{}", dir.join("mine.srm").display());
    let rules_uri = format!("file://{}", dir.join("rules.srm").display());
    let rules =
        "USE \"mine.srm\"\n\nRULE Halt (strength = 0.9)\nIF Bumped = true\nTHEN Action = Stop\n";
    let mut client = Client::start();
    initialize(&mut client);
    open(&mut client, &rules_uri, rules);
    assert_eq!(client.diagnostics(&rules_uri), Vec::<Value>::new());
    let hover = client.request("textDocument/hover", at(&rules_uri, 3, 4));
    let text = hover["result"]["contents"]["value"].as_str().unwrap();
    assert!(text.contains("SENSOR Bumped : bool"), "{text}");
    assert!(text.contains("the bumper is pressed"), "{text}");
    assert!(text.contains("vocabulary `Mine`"), "{text}");
    let found = client.request("textDocument/definition", at(&rules_uri, 3, 4));
    assert_eq!(found["result"]["uri"], vocab_uri);
    assert_eq!(
        found["result"]["range"]["start"],
        json!({"line": 1, "character": 7})
    );
    let found = client.request("textDocument/definition", at(&rules_uri, 0, 1));
    assert_eq!(found["result"]["uri"], vocab_uri, "a USE goes to the file");

    // The vocabulary opened and its sensor renamed, unsaved: the rules now
    // name a sensor it lacks.
    open(&mut client, &vocab_uri, vocab);
    client.notify(
        "textDocument/didChange",
        json!({"textDocument": {"uri": vocab_uri, "version": 2},
               "contentChanges": [{"text": vocab.replace("Bumped", "Bumper")}]}),
    );
    let diags = loop {
        let d = client.diagnostics(&rules_uri);
        if !d.is_empty() {
            break d;
        }
    };
    assert_eq!(diags[0]["code"], "E201", "{diags:?}");
    client.request("shutdown", Value::Null);
    client.notify("exit", Value::Null);
    assert!(client.child.wait().unwrap().success());
}

/// References and renaming through the protocol: the sensor's uses in a
/// vocabulary file with rules, renamed there in one edit that leaves the
/// file checking; a name of the vocabulary a file uses is refused, with why.
#[test]
fn names_are_found_where_used_and_renamed_where_owned() {
    let uri = "file:///tmp/rover.srm";
    let text = "PLATFORM Rover\nSENSOR Docked : bool\nACTION Wait\nACTION Roam\n\
                RULE Rest (strength = 0.9) IF Docked = true THEN Action = Wait\n\
                RULE Go (strength = 0.1) IF Docked = false THEN Action = Roam\n";
    let mut client = Client::start();
    let init = initialize(&mut client);
    let caps = &init["result"]["capabilities"];
    assert_eq!(caps["referencesProvider"], true);
    assert_eq!(caps["renameProvider"]["prepareProvider"], true);
    open(&mut client, uri, text);
    // `Docked` in the first rule (line 4): both uses, and the declaration
    // when asked for.
    let refs = |declaration: bool, client: &mut Client| {
        let mut p = at(uri, 4, 31);
        p["context"] = json!({"includeDeclaration": declaration});
        let found = client.request("textDocument/references", p);
        let lines: Vec<u64> = (found["result"].as_array().unwrap().iter())
            .map(|l| l["range"]["start"]["line"].as_u64().unwrap())
            .collect();
        lines
    };
    assert_eq!(refs(false, &mut client), [4, 5]);
    assert_eq!(refs(true, &mut client), [1, 4, 5]);
    let prepared = client.request("textDocument/prepareRename", at(uri, 1, 9));
    assert_eq!(
        prepared["result"],
        json!({"start": {"line": 1, "character": 7}, "end": {"line": 1, "character": 13}})
    );
    let mut p = at(uri, 1, 9);
    p["newName"] = json!("AtBase");
    let edit = client.request("textDocument/rename", p);
    let change = &edit["result"]["documentChanges"][0];
    assert_eq!(change["textDocument"], json!({"uri": uri, "version": 1}));
    let edits = change["edits"].as_array().unwrap();
    assert_eq!(edits.len(), 3, "{edit}");
    assert!(edits.iter().all(|e| e["newText"] == "AtBase"));

    // In a file using the standard vocabulary, its names are its own.
    let rules = "file:///tmp/rules.srm";
    open(
        &mut client,
        rules,
        "RULE Go (strength = 0.5) IF Stall = false THEN Action = MoveStraight (Speed = 0.3)
",
    );
    let mut p = at(rules, 0, 30);
    p["newName"] = json!("Stuck");
    let refused = client.request("textDocument/rename", p);
    assert!(
        refused["error"]["message"]
            .as_str()
            .unwrap()
            .contains("declared in the vocabulary this file uses"),
        "{refused}"
    );
    let mut p = at(rules, 0, 6);
    p["newName"] = json!("Cruise");
    let renamed = client.request("textDocument/rename", p);
    assert_eq!(
        renamed["result"]["documentChanges"][0]["edits"][0]["newText"],
        "Cruise"
    );

    // A vocabulary's name, renamed in its file, is renamed in the open
    // files that use it too, each at its version; they are references.
    let vocab = "file:///tmp/lsp-rename/arm.srm";
    let user = "file:///tmp/lsp-rename/rules/grab.srm";
    open(
        &mut client,
        vocab,
        "PLATFORM Arm
SENSOR Holding : bool
ACTION Grab
",
    );
    open(
        &mut client,
        user,
        "USE \"../arm.srm\"\nRULE G (strength = 0.5) IF Holding = false THEN Action = Grab\n",
    );
    let mut p = at(vocab, 1, 8);
    p["context"] = json!({"includeDeclaration": false});
    let found = client.request("textDocument/references", p);
    assert_eq!(found["result"][0]["uri"], user, "{found}");
    assert_eq!(
        found["result"][0]["range"]["start"],
        json!({"line": 1, "character": 27})
    );
    let mut p = at(vocab, 1, 8);
    p["newName"] = json!("Gripping");
    let renamed = client.request("textDocument/rename", p);
    let changes = renamed["result"]["documentChanges"].as_array().unwrap();
    let uris: Vec<&Value> = changes.iter().map(|c| &c["textDocument"]["uri"]).collect();
    assert_eq!(uris, [vocab, user], "{renamed}");
    assert_eq!(changes[1]["edits"].as_array().unwrap().len(), 1);
    client.request("shutdown", Value::Null);
    client.notify("exit", Value::Null);
    assert!(client.child.wait().unwrap().success());
}

/// A vocabulary's name renamed in its file is renamed in the rule files of
/// the workspace that use it, open (at their version) or not (at none,
/// their text on disk, which then checks); those are its references too.
/// Files in hidden folders and `target` are not looked at, nor files using
/// another vocabulary.
#[test]
fn renaming_a_vocabulary_name_reaches_the_files_not_open() {
    let dir = temp_dir("lsp_workspace");
    let uri = |file: &str| format!("file://{}/{file}", dir.display());
    let vocab = "PLATFORM Arm\nSENSOR Holding : bool\nACTION Grab\nACTION Drop\n";
    let uses = |path: &str| {
        format!(
            "USE \"{path}\"\nRULE G (strength = 0.5) IF Holding = false THEN Action = Grab\n\
             RULE D (strength = 0.5) IF Holding = true THEN Action = Drop\n"
        )
    };
    let files = [
        ("arm.srm", vocab.to_string()),
        ("rules/closed.srm", uses("../arm.srm")),
        ("rules/open.srm", uses("../arm.srm")),
        ("elsewhere.srm", uses("other/arm.srm")),
        ("other/arm.srm", vocab.to_string()),
        ("target/built.srm", uses("../arm.srm")),
        (".hidden/old.srm", uses("../arm.srm")),
    ];
    for (file, text) in &files {
        let path = dir.join(file);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, text).unwrap();
    }
    let mut client = Client::start();
    initialize_in(&mut client, json!([{"uri": uri(""), "name": "arms"}]));
    open(&mut client, &uri("arm.srm"), vocab);
    open(&mut client, &uri("rules/open.srm"), &uses("../arm.srm"));

    let mut p = at(&uri("arm.srm"), 1, 8);
    p["context"] = json!({"includeDeclaration": false});
    let found = client.request("textDocument/references", p);
    let places: Vec<(String, u64)> = (found["result"].as_array().unwrap().iter())
        .map(|l| {
            let line = l["range"]["start"]["line"].as_u64().unwrap();
            (l["uri"].as_str().unwrap().to_string(), line)
        })
        .collect();
    let (open_uri, closed_uri) = (uri("rules/open.srm"), uri("rules/closed.srm"));
    let expected = [
        (&open_uri, 1),
        (&open_uri, 2),
        (&closed_uri, 1),
        (&closed_uri, 2),
    ];
    let expected: Vec<(String, u64)> = expected.iter().map(|(u, l)| (u.to_string(), *l)).collect();
    assert_eq!(places, expected, "{found}");

    let mut p = at(&uri("arm.srm"), 1, 8);
    p["newName"] = json!("Gripping");
    let renamed = client.request("textDocument/rename", p);
    let changes = renamed["result"]["documentChanges"].as_array().unwrap();
    let documents: Vec<&Value> = changes.iter().map(|c| &c["textDocument"]).collect();
    assert_eq!(
        documents,
        [
            &json!({"uri": uri("arm.srm"), "version": 1}),
            &json!({"uri": open_uri, "version": 1}),
            &json!({"uri": closed_uri, "version": null}),
        ],
        "{renamed}"
    );
    // The closed file, edited as the editor would, checks against the
    // renamed vocabulary.
    let mut text = uses("../arm.srm");
    let edits = changes[2]["edits"].as_array().unwrap();
    for e in edits.iter().rev() {
        let (line, from) = (
            &e["range"]["start"]["line"],
            &e["range"]["start"]["character"],
        );
        let (line, from) = (
            line.as_u64().unwrap() as usize,
            from.as_u64().unwrap() as usize,
        );
        let start = text.lines().take(line).map(|l| l.len() + 1).sum::<usize>() + from;
        text.replace_range(
            start..start + "Holding".len(),
            e["newText"].as_str().unwrap(),
        );
    }
    assert_eq!(text, uses("../arm.srm").replace("Holding", "Gripping"));
    std::fs::write(dir.join("arm.srm"), vocab.replace("Holding", "Gripping")).unwrap();
    std::fs::write(dir.join("rules/closed.srm"), &text).unwrap();
    let o = srmc(
        &["check", dir.join("rules/closed.srm").to_str().unwrap()],
        None,
    );
    assert!(o.status.success(), "{}", stderr(&o));
    client.request("shutdown", Value::Null);
    client.notify("exit", Value::Null);
    assert!(client.child.wait().unwrap().success());
}

/// `workspace/symbol`: the names of the workspace's rule files that match
/// the query (its characters in order, case aside), open files as the
/// editor has them, the others as on disk; none from hidden folders.
#[test]
fn symbols_are_found_in_every_rule_file_of_the_workspace() {
    let dir = temp_dir("lsp_symbols");
    let rule = |name: &str| {
        format!(
            "RULE {name} (strength = 0.5) IF Stall = false THEN Action = MoveStraight (Speed = 0.3)\n"
        )
    };
    for (file, text) in [
        ("a.srm", rule("AvoidRobot")),
        ("runs/seed-1/best.srm", rule("AvoidWall") + &rule("Wander")),
        (".git/old.srm", rule("AvoidOld")),
    ] {
        let path = dir.join(file);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, text).unwrap();
    }
    let a = format!("file://{}/a.srm", dir.display());
    let mut client = Client::start();
    let init = initialize_in(
        &mut client,
        json!([{"uri": format!("file://{}", dir.display()), "name": "runs"}]),
    );
    assert_eq!(
        init["result"]["capabilities"]["workspaceSymbolProvider"],
        true
    );
    // Open, and edited in the editor: its text is the editor's.
    open(&mut client, &a, &rule("AvoidRobots"));
    let names = |query: &str, client: &mut Client| -> Vec<(String, String)> {
        let found = client.request("workspace/symbol", json!({"query": query}));
        (found["result"].as_array().unwrap().iter())
            .map(|s| {
                let file = s["containerName"].as_str().unwrap().to_string();
                (s["name"].as_str().unwrap().to_string(), file)
            })
            .collect()
    };
    let pair = |n: &str, f: &str| (n.to_string(), f.to_string());
    assert_eq!(
        names("avd", &mut client),
        [pair("AvoidRobots", "a.srm"), pair("AvoidWall", "best.srm")]
    );
    assert_eq!(names("WANDER", &mut client), [pair("Wander", "best.srm")]);
    assert_eq!(names("", &mut client).len(), 3);
    assert!(names("xyz", &mut client).is_empty());
    // Folders the editor adds and removes are searched, or no longer.
    let caps = &init["result"]["capabilities"]["workspace"]["workspaceFolders"];
    assert_eq!(
        caps,
        &json!({"supported": true, "changeNotifications": true})
    );
    let folder = |path: &std::path::Path| json!([{"uri": format!("file://{}", path.display()), "name": "f"}]);
    client.notify(
        "workspace/didChangeWorkspaceFolders",
        json!({"event": {"added": folder(&dir.join("runs")), "removed": folder(&dir)}}),
    );
    assert_eq!(
        names("", &mut client),
        [
            pair("AvoidRobots", "a.srm"),
            pair("AvoidWall", "best.srm"),
            pair("Wander", "best.srm")
        ],
        "the open file, and the added folder's"
    );
    client.notify(
        "workspace/didChangeWorkspaceFolders",
        json!({"event": {"added": [], "removed": folder(&dir.join("runs"))}}),
    );
    assert_eq!(names("", &mut client), [pair("AvoidRobots", "a.srm")]);
    client.request("shutdown", Value::Null);
    client.notify("exit", Value::Null);
    assert!(client.child.wait().unwrap().success());
}

#[test]
fn garbage_is_an_error_not_a_panic() {
    let o = srmc(&["lsp"], Some("Content-Length: 5\r\n\r\n{oops"));
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).starts_with("error: srmc lsp: "),
        "{}",
        stderr(&o)
    );
    assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
    // The input ends before `initialize`: an error too.
    let o = srmc(&["lsp"], Some(""));
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    // Or after it, without `shutdown`: the protocol's exit code 1, said so.
    let init = r#"{"jsonrpc":"2.0","id":1,"method":"initialize","params":{"capabilities":{}}}"#;
    let o = srmc(
        &["lsp"],
        Some(&format!("Content-Length: {}\r\n\r\n{init}", init.len())),
    );
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert_eq!(
        stderr(&o),
        "error: srmc lsp: the editor closed the connection without `shutdown`\n"
    );
}

#[test]
fn a_rule_that_never_fires_has_a_quick_fix_deleting_it() {
    let dir = temp_dir("lsp-shadowed");
    let uri = format!("file://{}", dir.join("rules.srm").display());
    let text = "RULE Wide (strength = 0.9)\nIF    EXIST ( Range < 2 )\nTHEN  Action = TurnLeft (Speed = 0, Turn_rate = 30)\n\nRULE Narrow (strength = 0.5)\nIF    EXIST ( Range < 1 )\nTHEN  Action = TurnRight (Speed = 0, Turn_rate = 30)\n";
    let mut client = Client::start();
    initialize(&mut client);
    open(&mut client, &uri, text);
    let diags = client.diagnostics(&uri);
    assert_eq!(diags.len(), 1, "{diags:?}");
    assert_eq!(diags[0]["code"], "W404");
    let fixes = client.request(
        "textDocument/codeAction",
        json!({"textDocument": {"uri": uri}, "range": diags[0]["range"],
               "context": {"diagnostics": diags}}),
    );
    let fix = &fixes["result"][0];
    assert_eq!(fix["title"], "Delete `RULE Narrow (strength = 0.5)`");
    let edit = &fix["edit"]["changes"][&uri][0];
    assert_eq!(edit["newText"], "");
    assert_eq!(
        edit["range"],
        json!({"start": {"line": 4, "character": 0}, "end": {"line": 6, "character": 52}})
    );
}
