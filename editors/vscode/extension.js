// The srm extension: `.srm` files are coloured by the TextMate grammar in
// `syntaxes/`, and served by `srmc lsp` (diagnostics as you type, formatting,
// hover, completion, go to definition, outline, semantic colours), which
// this starts for the editor's `.srm` documents.

const vscode = require("vscode");
const { LanguageClient } = require("vscode-languageclient/node");

let client;

/** The command that serves the language: `srm.server.path`, then `lsp`. */
function serverOptions() {
  const command = vscode.workspace.getConfiguration("srm").get("server.path") || "srmc";
  return { command, args: ["lsp"] };
}

function activate(context) {
  client = new LanguageClient("srm", "srm (srmc lsp)", serverOptions(), {
    documentSelector: [
      { scheme: "file", language: "srm" },
      { scheme: "untitled", language: "srm" },
    ],
  });
  context.subscriptions.push(
    vscode.workspace.onDidChangeConfiguration((e) => {
      if (e.affectsConfiguration("srm.server.path")) {
        vscode.window.showInformationMessage(
          "srm: reload the window to start the new `srm.server.path`",
        );
      }
    }),
  );
  return client.start().catch((error) => {
    vscode.window.showErrorMessage(
      `srm: could not start \`${serverOptions().command} lsp\` (${error.message}); ` +
        "install srmc (`cargo install --path srmc`) or set `srm.server.path`",
    );
  });
}

function deactivate() {
  return client ? client.stop() : undefined;
}

module.exports = { activate, deactivate, serverOptions };
