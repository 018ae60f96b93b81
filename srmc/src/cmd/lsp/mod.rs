//! `srmc lsp`: a language server for `.srm` rule files, over standard input
//! and output, for any editor that speaks the Language Server Protocol.
//!
//! It checks every open file as it is typed and publishes the diagnostics
//! `srmc check` reports (code, message, range, related places); formats a
//! file as `srmc fmt` does; describes the name under the cursor (a sensor's
//! type, range, unit and comment; an action's parameters and `NEEDS`);
//! completes sensors, track attributes, values, actions and parameters where
//! each may stand; offers the checker's fixes (a misspelt name's likely
//! intent) as quick fixes; goes to a name's declaration; outlines a file's
//! rules with their strengths and actions; and colours names by what they
//! name (semantic tokens). A `USE "vocab.srm"` that names an open file reads the
//! editor's text of it, so editing a vocabulary re-checks the rules using it.

mod complete;
mod cursor;
mod definition;
mod diagnostics;
mod highlight;
mod hover;
mod text;
mod uri;

use std::collections::BTreeMap;
use std::error::Error;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use lsp_server::{Connection, ErrorCode, Message, Notification, Request, Response};
use lsp_types as lsp;
use srm_compiler::ast::{self, Item, UseTarget};
use srm_compiler::check::{Checked, check_source};
use srm_compiler::vocab::STANDARD_SOURCE;

use crate::load::Source;
use text::{Encoding, LineIndex};

/// Serve editors: a language server for rule files on standard input and output.
#[derive(clap::Args)]
pub struct Args {
    /// Talk over standard input and output (the only transport; accepted
    /// because editors pass it).
    #[arg(long)]
    stdio: bool,
}

pub fn run(args: Args) -> ExitCode {
    let _ = args.stdio;
    let (connection, io_threads) = Connection::stdio();
    match serve(&connection) {
        Ok(Ended::Shutdown) => {}
        // The protocol's rule: exit code 1 when the input ends unannounced.
        Ok(Ended::Closed) => {
            eprintln!("error: srmc lsp: the editor closed the connection without `shutdown`");
            return ExitCode::from(1);
        }
        Err(e) => {
            eprintln!("error: srmc lsp: {e}");
            return ExitCode::from(1);
        }
    }
    drop(connection);
    match io_threads.join() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: srmc lsp: {e}");
            ExitCode::from(1)
        }
    }
}

type Failure = Box<dyn Error + Send + Sync>;

/// A request's answer: its result, or the protocol's error code and a message.
type Answer<R> = Result<R, (ErrorCode, String)>;

/// How a session ended without a fault.
#[derive(Debug, PartialEq)]
pub enum Ended {
    /// The client asked for `shutdown`, then `exit`.
    Shutdown,
    /// The input ended first.
    Closed,
}

/// Runs the protocol on `connection` until the client shuts it down or the
/// input ends.
pub fn serve(connection: &Connection) -> Result<Ended, Failure> {
    let (id, params) = match connection.initialize_start() {
        Err(e) if e.channel_is_disconnected() => return Ok(Ended::Closed),
        started => started?,
    };
    let params: lsp::InitializeParams = serde_json::from_value(params)?;
    let offered = params
        .capabilities
        .general
        .and_then(|g| g.position_encodings);
    let encoding = Encoding::negotiate(offered.as_deref());
    let result = lsp::InitializeResult {
        capabilities: capabilities(encoding),
        server_info: Some(lsp::ServerInfo {
            name: "srmc".to_string(),
            version: Some(env!("CARGO_PKG_VERSION").to_string()),
        }),
    };
    match connection.initialize_finish(id, serde_json::to_value(result)?) {
        Err(e) if e.channel_is_disconnected() => return Ok(Ended::Closed),
        finished => finished?,
    }
    let mut server = Server {
        encoding,
        docs: BTreeMap::new(),
    };
    for message in &connection.receiver {
        match message {
            Message::Request(request) => {
                if connection.handle_shutdown(&request)? {
                    return Ok(Ended::Shutdown);
                }
                connection.sender.send(server.respond(request).into())?;
            }
            Message::Notification(n) => {
                for out in server.notify(n) {
                    connection.sender.send(out.into())?;
                }
            }
            Message::Response(_) => {}
        }
    }
    Ok(Ended::Closed)
}

fn capabilities(encoding: Encoding) -> lsp::ServerCapabilities {
    lsp::ServerCapabilities {
        position_encoding: Some(encoding.kind()),
        text_document_sync: Some(lsp::TextDocumentSyncCapability::Options(
            lsp::TextDocumentSyncOptions {
                open_close: Some(true),
                change: Some(lsp::TextDocumentSyncKind::FULL),
                save: Some(lsp::TextDocumentSyncSaveOptions::Supported(true)),
                ..Default::default()
            },
        )),
        hover_provider: Some(lsp::HoverProviderCapability::Simple(true)),
        completion_provider: Some(lsp::CompletionOptions {
            trigger_characters: Some(vec!["(".into(), "{".into(), ",".into(), "=".into()]),
            ..Default::default()
        }),
        document_formatting_provider: Some(lsp::OneOf::Left(true)),
        code_action_provider: Some(lsp::CodeActionProviderCapability::Simple(true)),
        definition_provider: Some(lsp::OneOf::Left(true)),
        document_symbol_provider: Some(lsp::OneOf::Left(true)),
        semantic_tokens_provider: Some(
            lsp::SemanticTokensOptions {
                legend: highlight::legend(),
                full: Some(lsp::SemanticTokensFullOptions::Bool(true)),
                ..Default::default()
            }
            .into(),
        ),
        ..Default::default()
    }
}

/// The standard vocabulary's file, `stdlib/pioneer3at.srm`, when srmc runs
/// beside the source tree it was built from (the text built in is the same).
fn standard_file() -> Option<(lsp::Uri, String)> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../stdlib/pioneer3at.srm");
    let text = std::fs::read_to_string(&path).ok()?;
    let path = path.canonicalize().ok()?;
    (text == STANDARD_SOURCE).then_some((uri::from_path(&path)?, text))
}

/// An open file: the editor's text of it.
struct Document {
    uri: lsp::Uri,
    version: i32,
    text: String,
}

impl Document {
    /// The file's path, for a `file:` URI.
    fn path(&self) -> Option<PathBuf> {
        uri::to_path(&self.uri)
    }

    /// As a source for the checker: `USE` paths are relative to its folder.
    fn source(&self) -> Source {
        let path = self.path();
        let dir = path
            .as_deref()
            .and_then(Path::parent)
            .unwrap_or(Path::new("."));
        Source {
            name: path
                .as_ref()
                .map_or(self.uri.to_string(), |p| p.display().to_string()),
            dir: dir.to_path_buf(),
            text: self.text.clone(),
        }
    }
}

struct Server {
    encoding: Encoding,
    docs: BTreeMap<lsp::Uri, Document>,
}

impl Server {
    /// Checks `doc`, reading a used vocabulary from the editor if it is open;
    /// also returns the used vocabulary file's path and text.
    fn check(&self, doc: &Document) -> (ast::File, Checked, Option<(PathBuf, String)>) {
        let source = doc.source();
        let resolve = |path: &str| -> Result<String, String> {
            let full = source.dir.join(path);
            let open = self
                .docs
                .values()
                .find(|d| d.path().as_deref() == Some(&full));
            open.map_or_else(|| source.resolve(path), |d| Ok(d.text.clone()))
        };
        let (file, checked) = check_source(&doc.text, &resolve);
        let used = file.items.iter().find_map(|item| match item {
            Item::Use(u) => match &u.target {
                UseTarget::Path { path, .. } => Some((source.dir.join(path), resolve(path).ok()?)),
                UseTarget::Builtin(_) => None,
            },
            _ => None,
        });
        (file, checked, used)
    }

    fn diagnostics(&self, doc: &Document) -> Notification {
        let (_, checked, _) = self.check(doc);
        let index = LineIndex::new(&doc.text, self.encoding);
        let params = lsp::PublishDiagnosticsParams {
            uri: doc.uri.clone(),
            diagnostics: checked
                .diagnostics
                .iter()
                .map(|d| diagnostics::to_lsp(d, &doc.uri, &index))
                .collect(),
            version: Some(doc.version),
        };
        Notification::new("textDocument/publishDiagnostics".into(), params)
    }

    /// Every open file's diagnostics: an edit to one (a vocabulary) may
    /// change another's.
    fn all_diagnostics(&self) -> Vec<Notification> {
        self.docs.values().map(|d| self.diagnostics(d)).collect()
    }

    fn notify(&mut self, n: Notification) -> Vec<Notification> {
        match n.method.as_str() {
            "textDocument/didOpen" => {
                let Ok(p) = n.extract::<lsp::DidOpenTextDocumentParams>("textDocument/didOpen")
                else {
                    return vec![];
                };
                let d = p.text_document;
                self.docs.insert(
                    d.uri.clone(),
                    Document {
                        uri: d.uri,
                        version: d.version,
                        text: d.text,
                    },
                );
                self.all_diagnostics()
            }
            "textDocument/didChange" => {
                let Ok(p) = n.extract::<lsp::DidChangeTextDocumentParams>("textDocument/didChange")
                else {
                    return vec![];
                };
                let encoding = self.encoding;
                let Some(doc) = self.docs.get_mut(&p.text_document.uri) else {
                    return vec![];
                };
                for change in p.content_changes {
                    match change.range {
                        Some(range) => {
                            let index = LineIndex::new(&doc.text, encoding);
                            let (start, end) = (index.offset(range.start), index.offset(range.end));
                            doc.text.replace_range(start..end.max(start), &change.text);
                        }
                        None => doc.text = change.text,
                    }
                }
                doc.version = p.text_document.version;
                self.all_diagnostics()
            }
            "textDocument/didClose" => {
                let Ok(p) = n.extract::<lsp::DidCloseTextDocumentParams>("textDocument/didClose")
                else {
                    return vec![];
                };
                self.docs.remove(&p.text_document.uri);
                let cleared = lsp::PublishDiagnosticsParams {
                    uri: p.text_document.uri,
                    diagnostics: vec![],
                    version: None,
                };
                let mut out = vec![Notification::new(
                    "textDocument/publishDiagnostics".into(),
                    cleared,
                )];
                out.extend(self.all_diagnostics());
                out
            }
            "textDocument/didSave" => self.all_diagnostics(),
            _ => vec![],
        }
    }

    fn respond(&self, request: Request) -> Response {
        let id = request.id.clone();
        let result = match request.method.as_str() {
            "textDocument/hover" => self.handle(request, Self::hover),
            "textDocument/completion" => self.handle(request, Self::complete),
            "textDocument/formatting" => self.handle(request, Self::format),
            "textDocument/codeAction" => self.handle(request, Self::fixes),
            "textDocument/definition" => self.handle(request, Self::definition),
            "textDocument/documentSymbol" => self.handle(request, Self::symbols),
            "textDocument/semanticTokens/full" => self.handle(request, Self::highlight),
            method => Err((
                ErrorCode::MethodNotFound,
                format!("srmc lsp does not do `{method}`"),
            )),
        };
        match result {
            Ok(value) => Response::new_ok(id, value),
            Err((code, message)) => Response::new_err(id, code as i32, message),
        }
    }

    /// Decodes the parameters, then answers with `f`.
    fn handle<P: serde::de::DeserializeOwned, R: serde::Serialize>(
        &self,
        request: Request,
        f: fn(&Self, P) -> Answer<R>,
    ) -> Answer<serde_json::Value> {
        let method = request.method.clone();
        let (_, params) = request
            .extract::<P>(&method)
            .map_err(|e| (ErrorCode::InvalidParams, e.to_string()))?;
        let result = f(self, params)?;
        serde_json::to_value(result).map_err(|e| (ErrorCode::InternalError, e.to_string()))
    }

    fn doc(&self, uri: &lsp::Uri) -> Answer<&Document> {
        self.docs.get(uri).ok_or_else(|| {
            (
                ErrorCode::InvalidParams,
                format!("`{}` is not open", uri.as_str()),
            )
        })
    }

    fn hover(&self, p: lsp::HoverParams) -> Answer<Option<lsp::Hover>> {
        let at = p.text_document_position_params;
        let doc = self.doc(&at.text_document.uri)?;
        let (file, checked, used) = self.check(doc);
        let index = LineIndex::new(&doc.text, self.encoding);
        let mut sources = vec![doc.text.as_str()];
        sources.extend(used.as_ref().map(|(_, text)| text.as_str()));
        sources.push(STANDARD_SOURCE);
        let found = hover::at(&file, &checked.vocab, &sources, index.offset(at.position));
        Ok(found.map(|(span, text)| lsp::Hover {
            contents: lsp::HoverContents::Markup(lsp::MarkupContent {
                kind: lsp::MarkupKind::Markdown,
                value: text,
            }),
            range: Some(index.range(&span)),
        }))
    }

    fn complete(&self, p: lsp::CompletionParams) -> Answer<lsp::CompletionResponse> {
        let at = p.text_document_position;
        let doc = self.doc(&at.text_document.uri)?;
        let (_, checked, _) = self.check(doc);
        let offset = LineIndex::new(&doc.text, self.encoding).offset(at.position);
        Ok(lsp::CompletionResponse::Array(complete::at(
            &doc.text,
            &checked.vocab,
            offset,
        )))
    }

    /// Where the name under the cursor is declared: this file, the used
    /// vocabulary file, or the standard vocabulary's file when srmc runs
    /// beside its source tree.
    fn definition(&self, p: lsp::GotoDefinitionParams) -> Answer<Option<lsp::Location>> {
        let at = p.text_document_position_params;
        let doc = self.doc(&at.text_document.uri)?;
        let (file, _, used) = self.check(doc);
        let mut files = vec![definition::Declaring {
            uri: Some(doc.uri.clone()),
            text: doc.text.as_str(),
        }];
        if let Some((path, text)) = &used {
            let uri = std::path::absolute(path)
                .ok()
                .and_then(|p| uri::from_path(&p));
            files.push(definition::Declaring { uri, text });
        }
        let standard = standard_file();
        if let Some((uri, text)) = &standard {
            files.push(definition::Declaring {
                uri: Some(uri.clone()),
                text,
            });
        }
        let offset = LineIndex::new(&doc.text, self.encoding).offset(at.position);
        Ok(definition::at(&file, offset, &files).and_then(|(f, span)| {
            let range = LineIndex::new(f.text, self.encoding).range(&span);
            Some(lsp::Location::new(f.uri.clone()?, range))
        }))
    }

    /// The file's items, for the editor's outline: rules with their
    /// strength and action, and declarations.
    fn symbols(&self, p: lsp::DocumentSymbolParams) -> Answer<lsp::DocumentSymbolResponse> {
        let doc = self.doc(&p.text_document.uri)?;
        let (file, _) = srm_compiler::parse(&doc.text);
        let index = LineIndex::new(&doc.text, self.encoding);
        let symbol = |name: &ast::Ident, detail: String, kind, span: &ast::Span| {
            #[allow(deprecated, reason = "`deprecated` is a field the type still requires")]
            lsp::DocumentSymbol {
                name: name.name.clone(),
                detail: Some(detail),
                kind,
                tags: None,
                deprecated: None,
                range: index.range(span),
                selection_range: index.range(&name.span),
                children: None,
            }
        };
        let symbols = file.items.iter().filter_map(|item| {
            Some(match item {
                Item::Rule(r) => symbol(
                    &r.name,
                    format!("{} → {}", r.strength.value, r.action.name.name),
                    lsp::SymbolKind::FUNCTION,
                    &r.span,
                ),
                Item::Sensor(d) => {
                    symbol(&d.name, "sensor".into(), lsp::SymbolKind::FIELD, &d.span)
                }
                Item::Track(d) => symbol(
                    &d.name,
                    "track attribute".into(),
                    lsp::SymbolKind::FIELD,
                    &d.span,
                ),
                Item::Action(a) => {
                    symbol(&a.name, "action".into(), lsp::SymbolKind::METHOD, &a.span)
                }
                Item::Platform(id) => {
                    symbol(id, "platform".into(), lsp::SymbolKind::NAMESPACE, &id.span)
                }
                Item::Use(_) => return None,
            })
        });
        Ok(lsp::DocumentSymbolResponse::Nested(symbols.collect()))
    }

    /// The file's tokens by what they are, for the editor's colours.
    fn highlight(&self, p: lsp::SemanticTokensParams) -> Answer<lsp::SemanticTokensResult> {
        let doc = self.doc(&p.text_document.uri)?;
        let (file, _) = srm_compiler::parse(&doc.text);
        let index = LineIndex::new(&doc.text, self.encoding);
        Ok(lsp::SemanticTokensResult::Tokens(lsp::SemanticTokens {
            result_id: None,
            data: highlight::tokens(&doc.text, &file, &index),
        }))
    }

    /// Quick fixes for the diagnostics in the range: the name a misspelt one
    /// was probably meant to be.
    fn fixes(&self, p: lsp::CodeActionParams) -> Answer<Vec<lsp::CodeActionOrCommand>> {
        let doc = self.doc(&p.text_document.uri)?;
        let (_, checked, _) = self.check(doc);
        let index = LineIndex::new(&doc.text, self.encoding);
        let (start, end) = (index.offset(p.range.start), index.offset(p.range.end));
        let actions = checked.diagnostics.iter().filter_map(|d| {
            let fix = d.fix.as_ref()?;
            if fix.span.start > end || start > fix.span.end {
                return None;
            }
            let edit = lsp::TextEdit::new(index.range(&fix.span), fix.replacement.clone());
            #[allow(
                clippy::mutable_key_type,
                reason = "a `Uri` hashes and compares by its text, which never changes"
            )]
            let changes = [(doc.uri.clone(), vec![edit])].into_iter().collect();
            Some(lsp::CodeActionOrCommand::CodeAction(lsp::CodeAction {
                title: format!("Write `{}`", fix.replacement),
                kind: Some(lsp::CodeActionKind::QUICKFIX),
                diagnostics: Some(vec![diagnostics::to_lsp(d, &doc.uri, &index)]),
                edit: Some(lsp::WorkspaceEdit {
                    changes: Some(changes),
                    ..Default::default()
                }),
                is_preferred: Some(true),
                ..Default::default()
            }))
        });
        Ok(actions.collect())
    }

    fn format(&self, p: lsp::DocumentFormattingParams) -> Answer<Vec<lsp::TextEdit>> {
        let doc = self.doc(&p.text_document.uri)?;
        let formatted = srm_compiler::format_source(&doc.text)
            .map_err(|e| (ErrorCode::RequestFailed, format!("not formatted: {e}")))?;
        if formatted == doc.text {
            return Ok(vec![]);
        }
        let all = LineIndex::new(&doc.text, self.encoding).all();
        Ok(vec![lsp::TextEdit::new(all, formatted)])
    }
}
