//! `srmc lsp`: a language server for `.srm` rule files, over standard input
//! and output, for any editor that speaks the Language Server Protocol.
//!
//! It checks every open file as it is typed and publishes the diagnostics
//! `srmc check` reports (code, message, range, related places); formats a
//! file as `srmc fmt` does; describes the name under the cursor (a sensor's
//! type, range, unit and comment; an action's parameters and `NEEDS`);
//! completes sensors, track attributes, values, actions and parameters where
//! each may stand; offers the checker's fixes (a misspelt name's likely
//! intent) as quick fixes; goes to a name's declaration; finds a name's
//! references and renames it (a vocabulary's names in the workspace's rule
//! files using it too); outlines a file's rules with their strengths and
//! actions; and colours names by what they name (semantic tokens). A `USE "vocab.srm"` that names an open file reads the
//! editor's text of it, so editing a vocabulary re-checks the rules using it.

mod complete;
mod cursor;
mod definition;
mod diagnostics;
mod highlight;
mod hover;
mod references;
mod requests;
mod server;
mod symbols;
mod text;
mod uri;
mod workspace;

use std::collections::BTreeMap;
use std::error::Error;
use std::process::ExitCode;

use lsp_server::{Connection, Message};
use lsp_types as lsp;

use server::Server;
use text::Encoding;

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
    let roots = workspace::roots(&params);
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
        roots,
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
        references_provider: Some(lsp::OneOf::Left(true)),
        rename_provider: Some(lsp::OneOf::Right(lsp::RenameOptions {
            prepare_provider: Some(true),
            work_done_progress_options: Default::default(),
        })),
        document_symbol_provider: Some(lsp::OneOf::Left(true)),
        workspace_symbol_provider: Some(lsp::OneOf::Left(true)),
        workspace: Some(lsp::WorkspaceServerCapabilities {
            workspace_folders: Some(lsp::WorkspaceFoldersServerCapabilities {
                supported: Some(true),
                change_notifications: Some(lsp::OneOf::Left(true)),
            }),
            file_operations: None,
        }),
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
