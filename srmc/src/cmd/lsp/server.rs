//! The server's state: the open documents, each the editor's text of a file,
//! checked as `srmc check` does, and the workspace's folders; and the
//! notifications that keep the documents in step (open, change, save,
//! close), each answered with every open document's diagnostics.

use std::borrow::Cow;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use lsp_server::Notification;
use lsp_types as lsp;
use srm_compiler::ast;
use srm_compiler::check::{Checked, check_source};
use srm_compiler::vocab::STANDARD_SOURCE;

use super::diagnostics;
use super::text::{Encoding, LineIndex};
use super::{uri, workspace};
use crate::load::Source;

/// The standard vocabulary's file, `stdlib/pioneer3at.srm`, when srmc runs
/// beside the source tree it was built from (the text built in is the same).
pub(super) fn standard_file() -> Option<(lsp::Uri, String)> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../stdlib/pioneer3at.srm");
    let text = std::fs::read_to_string(&path).ok()?;
    let path = path.canonicalize().ok()?;
    (text == STANDARD_SOURCE).then_some((uri::from_path(&path)?, text))
}

/// An open file: the editor's text of it.
pub(super) struct Document {
    pub(super) uri: lsp::Uri,
    pub(super) version: i32,
    pub(super) text: String,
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

/// A rule file: an open document, or a file of the workspace the editor
/// has not opened (no version: its text on disk).
pub(super) struct RuleFile<'s> {
    pub(super) uri: lsp::Uri,
    pub(super) text: Cow<'s, str>,
    pub(super) version: Option<i32>,
}

pub(super) struct Server {
    pub(super) encoding: Encoding,
    pub(super) docs: BTreeMap<lsp::Uri, Document>,
    /// The workspace's folders, whose rule files may use an open vocabulary.
    pub(super) roots: Vec<PathBuf>,
}

impl Server {
    /// Checks `doc`, reading a used vocabulary from the editor if it is open;
    /// also returns the used vocabulary file's path and text.
    pub(super) fn check(&self, doc: &Document) -> (ast::File, Checked, Option<(PathBuf, String)>) {
        let source = doc.source();
        let resolve = |path: &str| -> Result<String, String> {
            let full = lexical(&source.dir.join(path));
            let open = self
                .docs
                .values()
                .find(|d| d.path().map(|p| lexical(&p)) == Some(full.clone()));
            open.map_or_else(|| source.resolve(path), |d| Ok(d.text.clone()))
        };
        let (file, checked) = check_source(&doc.text, &resolve);
        let used =
            (file.used_path()).and_then(|path| Some((source.dir.join(path), resolve(path).ok()?)));
        (file, checked, used)
    }

    /// The rule files of the session: the open documents, then the `.srm`
    /// files of the workspace's folders not open, in path order.
    pub(super) fn files(&self) -> Vec<RuleFile<'_>> {
        let open = self.docs.values().map(|d| RuleFile {
            uri: d.uri.clone(),
            text: Cow::Borrowed(&d.text),
            version: Some(d.version),
        });
        let open_paths: Vec<PathBuf> = (self.docs.values())
            .filter_map(|d| Some(lexical(&d.path()?)))
            .collect();
        let closed = workspace::srm_files(&self.roots)
            .into_iter()
            .filter(|p| !open_paths.contains(&lexical(p)))
            .filter_map(|p| {
                Some(RuleFile {
                    uri: uri::from_path(&p)?,
                    text: Cow::Owned(crate::fsutil::read_text(&p).ok()?),
                    version: None,
                })
            });
        open.chain(closed).collect()
    }

    /// The other rule files that use `doc` as their vocabulary (`USE
    /// "path"` naming its file), open or not ([`Server::files`]).
    pub(super) fn users(&self, doc: &Document) -> Vec<RuleFile<'_>> {
        let Some(vocab) = doc.path().map(|p| lexical(&p)) else {
            return Vec::new();
        };
        (self.files().into_iter())
            .filter(|f| f.uri != doc.uri)
            .filter(|f| uri::to_path(&f.uri).is_some_and(|p| uses(&p, &f.text, &vocab)))
            .collect()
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

    pub(super) fn notify(&mut self, n: Notification) -> Vec<Notification> {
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
            "workspace/didChangeWorkspaceFolders" => {
                let method = "workspace/didChangeWorkspaceFolders";
                if let Ok(p) = n.extract::<lsp::DidChangeWorkspaceFoldersParams>(method) {
                    workspace::change(&mut self.roots, &p.event);
                }
                vec![]
            }
            _ => vec![],
        }
    }
}

/// Whether the rule file at `path`, of `text`, uses the vocabulary file
/// `vocab` (a lexical path).
fn uses(path: &Path, text: &str, vocab: &Path) -> bool {
    let (file, _) = srm_compiler::parse(text);
    let dir = path.parent().unwrap_or(Path::new("."));
    file.used_path()
        .is_some_and(|used| lexical(&dir.join(used)) == vocab)
}

/// `path` with its `.` and `..` components resolved as text (no link is
/// followed), so that `rules/../mine.srm` names the open `mine.srm`.
fn lexical(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in path.components() {
        match c {
            std::path::Component::CurDir => {}
            std::path::Component::ParentDir if out.file_name().is_some() => {
                out.pop();
            }
            // The root's parent is the root.
            std::path::Component::ParentDir if out.has_root() && out.parent().is_none() => {}
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_compare_with_dots_resolved() {
        assert_eq!(
            lexical(Path::new("/a/b/../c/./d.srm")),
            Path::new("/a/c/d.srm")
        );
        assert_eq!(lexical(Path::new("../x.srm")), Path::new("../x.srm"));
        assert_eq!(lexical(Path::new("/../x.srm")), Path::new("/x.srm"));
    }
}
