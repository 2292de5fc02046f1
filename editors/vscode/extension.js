// Starts `cindy lsp` for .kb, .pddl, .map and .scenario files.
const vscode = require("vscode");
const { LanguageClient } = require("vscode-languageclient/node");

let client;

function activate(context) {
  const command = vscode.workspace.getConfiguration("cindy").get("path", "cindy");
  const server = { command, args: ["lsp"] };
  client = new LanguageClient("cindy", "cindy", server, {
    documentSelector: ["cindy-kb", "pddl", "cindy-map", "cindy-scenario"].map((language) => ({ scheme: "file", language })),
  });
  context.subscriptions.push(client);
  client.start();
}

function deactivate() {
  return client ? client.stop() : undefined;
}

module.exports = { activate, deactivate };
