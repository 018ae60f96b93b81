//! The rule files of the workspace's folders, open in the editor or not:
//! where a vocabulary's names are used, so that renaming one renames its
//! uses in files the editor has not opened too.

use std::path::{Path, PathBuf};

/// Files found beyond this many are not looked at: a folder that large is
/// not a project of rule files (a home directory opened by mistake).
const MAX_FILES: usize = 5_000;

/// Folders this deep below a workspace folder are not entered.
const MAX_DEPTH: usize = 16;

/// The folders of the workspace the editor opened (`workspaceFolders`, or
/// the older `rootUri`), as paths.
pub(super) fn roots(params: &lsp_types::InitializeParams) -> Vec<PathBuf> {
    #[allow(deprecated, reason = "older clients send only `rootUri`")]
    let uris: Vec<&lsp_types::Uri> = match &params.workspace_folders {
        Some(folders) => folders.iter().map(|f| &f.uri).collect(),
        None => params.root_uri.iter().collect(),
    };
    let mut roots: Vec<PathBuf> = uris.into_iter().filter_map(super::uri::to_path).collect();
    roots.sort();
    roots.dedup();
    roots
}

/// `roots` after the editor added and removed folders
/// (`workspace/didChangeWorkspaceFolders`).
pub(super) fn change(roots: &mut Vec<PathBuf>, event: &lsp_types::WorkspaceFoldersChangeEvent) {
    let paths = |folders: &[lsp_types::WorkspaceFolder]| -> Vec<PathBuf> {
        (folders.iter())
            .filter_map(|f| super::uri::to_path(&f.uri))
            .collect()
    };
    let removed = paths(&event.removed);
    roots.retain(|r| !removed.contains(r));
    roots.extend(paths(&event.added));
    roots.sort();
    roots.dedup();
}

/// The `.srm` files under `roots`, sorted, each once: hidden folders and
/// files (`.git`), `target` and `node_modules` skipped, no link followed,
/// at most [`MAX_FILES`].
pub(super) fn srm_files(roots: &[PathBuf]) -> Vec<PathBuf> {
    let mut found = Vec::new();
    for root in roots {
        walk(root, 0, &mut found);
    }
    found.sort();
    found.dedup();
    found.truncate(MAX_FILES);
    found
}

fn walk(dir: &Path, depth: usize, found: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<_> = entries.filter_map(Result::ok).collect();
    entries.sort_by_key(|e| e.file_name());
    for entry in entries {
        if found.len() >= MAX_FILES {
            return;
        }
        let name = entry.file_name();
        let name = name.to_string_lossy();
        if name.starts_with('.') || name == "target" || name == "node_modules" {
            continue;
        }
        // The entry's own type: a link is neither a file nor a folder here.
        let Ok(kind) = entry.file_type() else {
            continue;
        };
        let path = entry.path();
        if kind.is_dir() && depth < MAX_DEPTH {
            walk(&path, depth + 1, found);
        } else if kind.is_file() && path.extension().is_some_and(|e| e == "srm") {
            found.push(path);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rule_files_are_found_below_the_roots_and_nowhere_hidden() {
        let dir = std::env::temp_dir().join(format!("srmc-lsp-workspace-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        for file in [
            "a.srm",
            "rules/b.srm",
            "rules/deep/c.srm",
            "rules/notes.txt",
            ".git/d.srm",
            "target/e.srm",
            "node_modules/x/f.srm",
            "rules/.hidden.srm",
        ] {
            let path = dir.join(file);
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(path, "").unwrap();
        }
        #[cfg(unix)]
        std::os::unix::fs::symlink(dir.join("rules"), dir.join("link")).unwrap();
        let found = srm_files(&[dir.clone(), dir.join("rules")]);
        let names: Vec<_> = found
            .iter()
            .map(|p| p.strip_prefix(&dir).unwrap())
            .collect();
        assert_eq!(
            names,
            [
                Path::new("a.srm"),
                Path::new("rules/b.srm"),
                Path::new("rules/deep/c.srm")
            ]
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
