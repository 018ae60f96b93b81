//! The requests an editor makes of an open document: hover, completion,
//! definition, references, renaming, outline, colours, quick fixes and
//! formatting.

use lsp_server::{ErrorCode, Request, Response};
use lsp_types as lsp;
use srm_compiler::ast;
use srm_compiler::vocab::STANDARD_SOURCE;

use super::server::{Document, RuleFile, Server, standard_file};
use super::text::LineIndex;
use super::{complete, definition, diagnostics, highlight, hover, references, symbols, uri};

/// A request's answer: its result, or the protocol's error code and a message.
type Answer<R> = Result<R, (ErrorCode, String)>;

/// The most names `workspace/symbol` answers with: an editor shows a list
/// to narrow by typing, not thousands.
const MAX_SYMBOLS: usize = 1_000;

impl Server {
    pub(super) fn respond(&self, request: Request) -> Response {
        let id = request.id.clone();
        let result = match request.method.as_str() {
            "textDocument/hover" => self.handle(request, Self::hover),
            "textDocument/completion" => self.handle(request, Self::complete),
            "textDocument/formatting" => self.handle(request, Self::format),
            "textDocument/codeAction" => self.handle(request, Self::fixes),
            "textDocument/definition" => self.handle(request, Self::definition),
            "textDocument/documentSymbol" => self.handle(request, Self::symbols),
            "textDocument/semanticTokens/full" => self.handle(request, Self::highlight),
            "textDocument/references" => self.handle(request, Self::references),
            "textDocument/prepareRename" => self.handle(request, Self::prepare_rename),
            "textDocument/rename" => self.handle(request, Self::rename),
            "workspace/symbol" => self.handle(request, Self::workspace_symbols),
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

    /// Where in the document the name under the cursor is used (and
    /// declared, if the editor asks and it is declared here), and, for a
    /// vocabulary name the document declares, in the rule files using it,
    /// open or in the workspace's folders.
    fn references(&self, p: lsp::ReferenceParams) -> Answer<Option<Vec<lsp::Location>>> {
        let at = p.text_document_position;
        let doc = self.doc(&at.text_document.uri)?;
        let (file, _) = srm_compiler::parse(&doc.text);
        let index = LineIndex::new(&doc.text, self.encoding);
        let offset = index.offset(at.position);
        let spans = references::at(&file, offset, p.context.include_declaration);
        let mut found: Vec<lsp::Location> = (spans.iter())
            .map(|s| lsp::Location::new(doc.uri.clone(), index.range(s)))
            .collect();
        for (user, spans) in self.used_in_users(doc, &file, offset) {
            let index = LineIndex::new(&user.text, self.encoding);
            found.extend(
                spans
                    .iter()
                    .map(|s| lsp::Location::new(user.uri.clone(), index.range(s))),
            );
        }
        Ok((!found.is_empty()).then_some(found))
    }

    /// For a vocabulary name `doc` declares at `offset`, its uses in each
    /// other rule file that uses `doc` as its vocabulary, open or in the
    /// workspace's folders.
    fn used_in_users(
        &self,
        doc: &Document,
        file: &ast::File,
        offset: usize,
    ) -> Vec<(RuleFile<'_>, Vec<ast::Span>)> {
        let Some(target) = references::vocabulary_name(file, offset) else {
            return Vec::new();
        };
        (self.users(doc).into_iter())
            .map(|user| {
                let (used, _) = srm_compiler::parse(&user.text);
                (user, references::uses(&used, &target))
            })
            .filter(|(_, spans)| !spans.is_empty())
            .collect()
    }

    /// The range of the name to rename, or why it cannot be renamed here.
    fn prepare_rename(
        &self,
        p: lsp::TextDocumentPositionParams,
    ) -> Answer<Option<lsp::PrepareRenameResponse>> {
        let doc = self.doc(&p.text_document.uri)?;
        let (file, _) = srm_compiler::parse(&doc.text);
        let index = LineIndex::new(&doc.text, self.encoding);
        let span = references::renamable(&file, index.offset(p.position))
            .map_err(|why| (ErrorCode::InvalidRequest, why))?;
        Ok(Some(lsp::PrepareRenameResponse::Range(index.range(&span))))
    }

    /// The edits renaming the name under the cursor everywhere in the
    /// document ([`references::rename`]), and in the rule files using a
    /// vocabulary name it declares, open or in the workspace's folders.
    fn rename(&self, p: lsp::RenameParams) -> Answer<Option<lsp::WorkspaceEdit>> {
        let at = p.text_document_position;
        let doc = self.doc(&at.text_document.uri)?;
        let (file, _) = srm_compiler::parse(&doc.text);
        let index = LineIndex::new(&doc.text, self.encoding);
        let offset = index.offset(at.position);
        let spans = references::rename(&file, offset, &p.new_name)
            .map_err(|why| (ErrorCode::InvalidRequest, why))?;
        // Each of a version of its document (an editor refuses it on
        // another), or of none for a file not open: the text on disk.
        let edit = |uri: &lsp::Uri, text: &str, version, spans: &[ast::Span]| {
            let index = LineIndex::new(text, self.encoding);
            let edits = (spans.iter())
                .map(|s| lsp::OneOf::Left(lsp::TextEdit::new(index.range(s), p.new_name.clone())))
                .collect();
            lsp::TextDocumentEdit {
                text_document: lsp::OptionalVersionedTextDocumentIdentifier {
                    uri: uri.clone(),
                    version,
                },
                edits,
            }
        };
        let mut edits = vec![edit(&doc.uri, &doc.text, Some(doc.version), &spans)];
        for (user, spans) in self.used_in_users(doc, &file, offset) {
            edits.push(edit(&user.uri, &user.text, user.version, &spans));
        }
        Ok(Some(lsp::WorkspaceEdit {
            document_changes: Some(lsp::DocumentChanges::Edits(edits)),
            ..Default::default()
        }))
    }

    /// The named items of every rule file of the session whose name
    /// matches the query ([`symbols::matches`]), open or in the workspace's
    /// folders, each with its file's name; at most [`MAX_SYMBOLS`].
    fn workspace_symbols(
        &self,
        p: lsp::WorkspaceSymbolParams,
    ) -> Answer<Option<lsp::WorkspaceSymbolResponse>> {
        let mut found = Vec::new();
        for f in self.files() {
            let (file, _) = srm_compiler::parse(&f.text);
            let index = LineIndex::new(&f.text, self.encoding);
            let container = uri::to_path(&f.uri)
                .and_then(|p| Some(p.file_name()?.to_string_lossy().into_owned()));
            let entries = symbols::outline(&file).into_iter();
            #[allow(deprecated, reason = "`deprecated` is a field the type still requires")]
            found.extend(
                entries
                    .filter(|e| symbols::matches(&p.query, &e.name.name))
                    .map(|e| lsp::SymbolInformation {
                        name: e.name.name.clone(),
                        kind: e.kind,
                        tags: None,
                        deprecated: None,
                        location: lsp::Location::new(f.uri.clone(), index.range(&e.name.span)),
                        container_name: container.clone(),
                    }),
            );
            if found.len() >= MAX_SYMBOLS {
                found.truncate(MAX_SYMBOLS);
                break;
            }
        }
        Ok(Some(lsp::WorkspaceSymbolResponse::Flat(found)))
    }

    /// The file's items, for the editor's outline: rules with their
    /// strength and action, and declarations.
    fn symbols(&self, p: lsp::DocumentSymbolParams) -> Answer<lsp::DocumentSymbolResponse> {
        let doc = self.doc(&p.text_document.uri)?;
        let (file, _) = srm_compiler::parse(&doc.text);
        let index = LineIndex::new(&doc.text, self.encoding);
        #[allow(deprecated, reason = "`deprecated` is a field the type still requires")]
        let symbols = symbols::outline(&file)
            .into_iter()
            .map(|e| lsp::DocumentSymbol {
                name: e.name.name.clone(),
                detail: Some(e.detail),
                kind: e.kind,
                tags: None,
                deprecated: None,
                range: index.range(e.span),
                selection_range: index.range(&e.name.span),
                children: None,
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
    /// was probably meant to be, the deletion of a rule that never fires or
    /// repeats another.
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
            let title = if fix.replacement.is_empty() {
                let gone = doc.text[fix.span.clone()]
                    .lines()
                    .next()
                    .unwrap_or_default();
                format!("Delete `{}`", gone.trim())
            } else {
                format!("Write `{}`", fix.replacement)
            };
            Some(lsp::CodeActionOrCommand::CodeAction(lsp::CodeAction {
                title,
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
