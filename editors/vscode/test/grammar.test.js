// The TextMate grammar, run by the engine VS Code runs it with
// (vscode-textmate on Oniguruma): keywords, names, numbers, comments and
// actions get their scopes, on made-up lines and on every rule file of the
// repository; every keyword the compiler's lexer reserves is coloured.

const { test } = require("node:test");
const assert = require("node:assert/strict");
const fs = require("node:fs");
const path = require("node:path");
const vsctm = require("vscode-textmate");
const oniguruma = require("vscode-oniguruma");

const here = path.join(__dirname, "..");
const repo = path.join(here, "..", "..");
const grammarPath = path.join(here, "syntaxes", "srm.tmLanguage.json");

let loaded;
/** The grammar, loaded once. */
function grammar() {
  loaded ??= (async () => {
    const wasm = fs.readFileSync(
      path.join(here, "node_modules", "vscode-oniguruma", "release", "onig.wasm"),
    );
    await oniguruma.loadWASM(wasm.buffer);
    const registry = new vsctm.Registry({
      onigLib: Promise.resolve({
        createOnigScanner: (patterns) => new oniguruma.OnigScanner(patterns),
        createOnigString: (s) => new oniguruma.OnigString(s),
      }),
      loadGrammar: async (scope) =>
        scope === "source.srm"
          ? vsctm.parseRawGrammar(fs.readFileSync(grammarPath, "utf8"), grammarPath)
          : null,
    });
    return registry.loadGrammar("source.srm");
  })();
  return loaded;
}

/** Every token of `text`, line by line: its text, line, start and scopes. */
async function tokens(text) {
  const g = await grammar();
  let stack = vsctm.INITIAL;
  const out = [];
  text.split("\n").forEach((line, n) => {
    const r = g.tokenizeLine(line, stack);
    for (const t of r.tokens) {
      out.push({
        text: line.slice(t.startIndex, t.endIndex),
        line: n,
        start: t.startIndex,
        end: t.endIndex,
        scopes: t.scopes,
      });
    }
    stack = r.ruleStack;
  });
  return out;
}

/** The innermost scope at the first stand-alone `word` of `text`: every
 * token it spans has that scope, and none reaches beyond the word. */
async function scopeOf(text, word) {
  const lines = text.split("\n");
  const escaped = word.replace(/[.*+?^${}()|[\]\\]/g, "\\$&");
  const alone = new RegExp(`(?<![A-Za-z0-9_.-])${escaped}(?![A-Za-z0-9_])`);
  const line = lines.findIndex((l) => alone.test(l));
  assert.ok(line >= 0, `no \`${word}\` in ${JSON.stringify(text)}`);
  const start = lines[line].search(alone);
  const end = start + word.length;
  const spanned = (await tokens(text)).filter(
    (t) => t.line === line && t.start < end && t.end > start,
  );
  const inner = spanned.map((t) => t.scopes[t.scopes.length - 1]);
  assert.ok(new Set(inner).size === 1, `\`${word}\` spans ${inner.join(", ")}`);
  if (inner[0] !== "source.srm") {
    assert.ok(
      spanned[0].start === start && spanned[spanned.length - 1].end === end,
      `\`${word}\`'s scope ${inner[0]} reaches beyond it`,
    );
  }
  return inner[0];
}

const PAPER = fs.readFileSync(path.join(repo, "examples", "paper_rule.srm"), "utf8");

test("the paper's rule gets its scopes", async () => {
  const expected = {
    RULE: "keyword.other.item.srm",
    AvdFrontRobot: "entity.name.function.srm",
    strength: "variable.language.srm",
    "0.85": "constant.numeric.srm",
    IF: "keyword.control.srm",
    AND: "keyword.operator.logical.srm",
    false: "constant.language.boolean.srm",
    EXIST: "keyword.other.srm",
    "-15": "constant.numeric.srm",
    "<": "keyword.operator.comparison.srm",
    THEN: "keyword.control.srm",
    Action: "variable.language.srm",
    TurnLeft: "support.function.action.srm",
    Stall: "source.srm",
  };
  for (const [word, scope] of Object.entries(expected)) {
    assert.equal(await scopeOf(PAPER, word), scope, word);
  }
});

test("declarations, types, strings and expectations", async () => {
  const src = [
    'USE "rover.srm"',
    "PLATFORM Rover",
    "SENSOR Battery : real [0, 100] %",
    "TRACK Kind : enum { Rover, Rock }",
    "ACTION Seek (Speed : real [0, 2] m/s) NEEDS EXIST (Kind = Rock)",
    "EXPECT NoSeekWhenLow IF Battery < 1e1 THEN NOT Action = {Seek, Drive} AND Speed <= 0.2",
  ].join("\n");
  const expected = {
    USE: "keyword.other.item.srm",
    '"rover.srm"': "string.quoted.double.srm",
    Rover: "entity.name.type.srm",
    Battery: "entity.name.type.srm",
    real: "storage.type.srm",
    enum: "storage.type.srm",
    Seek: "entity.name.type.srm",
    NEEDS: "keyword.other.srm",
    NoSeekWhenLow: "entity.name.function.srm",
    "1e1": "constant.numeric.srm",
    NOT: "keyword.operator.logical.srm",
    "{": "punctuation.section.braces.srm",
  };
  for (const [word, scope] of Object.entries(expected)) {
    assert.equal(await scopeOf(src, word), scope, word);
  }
});

test("every keyword the lexer reserves is coloured, and no name that merely contains one", async () => {
  const lex = fs.readFileSync(path.join(repo, "compiler", "src", "lex.rs"), "utf8");
  const list = lex.match(/pub const KEYWORDS: &\[&str\] = &\[([^\]]*)\]/);
  assert.ok(list, "KEYWORDS in compiler/src/lex.rs");
  const keywords = [...list[1].matchAll(/"([^"]+)"/g)].map((m) => m[1]);
  assert.ok(keywords.length >= 19, keywords.join(" "));
  for (const kw of keywords) {
    const scope = await scopeOf(`x ${kw} y`, kw);
    assert.notEqual(scope, "source.srm", `${kw} is not coloured`);
    for (const name of [`${kw}_x`, `x${kw}`, `${kw}2`]) {
      assert.equal(await scopeOf(`x ${name} y`, name), "source.srm", name);
    }
  }
  // Numbers stand alone; a name with digits is a name.
  assert.equal(await scopeOf("R2 = 2", "R2"), "source.srm");
  assert.equal(await scopeOf("Range < 2.5", "2.5"), "constant.numeric.srm");
});

/** The rule files of the repository: examples, the standard library, test programs. */
function ruleFiles() {
  const found = [];
  const walk = (dir) => {
    for (const e of fs.readdirSync(dir, { withFileTypes: true })) {
      const p = path.join(dir, e.name);
      if (e.isDirectory()) walk(p);
      else if (e.name.endsWith(".srm")) found.push(p);
    }
  };
  for (const d of ["examples", "stdlib", path.join("tests", "e2e", "programs")]) {
    walk(path.join(repo, d));
  }
  return found;
}

test("every rule file of the repository: comments, rule names and actions", async () => {
  const files = ruleFiles();
  assert.ok(files.length >= 8, files.join(" "));
  let rules = 0;
  for (const file of files) {
    const text = fs.readFileSync(file, "utf8");
    const all = await tokens(text);
    text.split("\n").forEach((line, n) => {
      const on = all.filter((t) => t.line === n && t.text.trim() !== "");
      const inner = (t) => t.scopes[t.scopes.length - 1];
      if (line.trim().startsWith("//")) {
        assert.ok(on.every((t) => inner(t).startsWith("comment.")), `${file}:${n + 1}`);
      }
      const rule = line.match(/^\s*(RULE|EXPECT)\s+(\w+)/);
      if (rule) {
        rules += 1;
        const name = on.find((t) => t.text === rule[2]);
        assert.equal(inner(name), "entity.name.function.srm", `${file}:${n + 1}`);
      }
      const action = line.match(/\bAction\s*=\s*(\w+)/);
      if (action && !line.trim().startsWith("//")) {
        const name = on.find((t) => t.text === action[1]);
        assert.equal(inner(name), "support.function.action.srm", `${file}:${n + 1}`);
      }
    });
  }
  assert.ok(rules >= 20, `${rules} rules and expectations`);
});
