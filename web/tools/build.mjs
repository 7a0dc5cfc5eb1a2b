// Builds the page that `bopbop serve` serves by default (docs/web.md, "How it is built"), from
// whatever web/ holds:
//   - each local `<script type="module" src>` of index.html (main.js) becomes one minified,
//     tree-shaken module, bundled by esbuild with three and uPlot from web/node_modules (pinned in
//     web/package-lock.json), so the import map and the modulepreload list are not needed;
//   - the stylesheets index.html links become one minified stylesheet, in the same order;
//   - both are written as assets/<name>.<hash>.<ext>, the hash that of their content, which the
//     server caches for a year as immutable;
//   - index.html names them instead, without the import map, the modulepreload links and the
//     comments, and its Content-Security-Policy allows the inline scripts it still has by their
//     SHA-256 (none today: script-src 'self');
//   - every other file of web/ is copied as it is (not node_modules, tools/, package files);
//   - a .gz (gzip -9) is written beside each text file when it is smaller.
// The output folder is emptied first.
//   node web/tools/build.mjs OUT_DIR [--depfile FILE]
// --depfile writes a Make-style list of every input (for CMake's DEPFILE), so that a change in any
// module found through the imports rebuilds the page.
import { createHash } from 'node:crypto';
import { existsSync, mkdirSync, readFileSync, readdirSync, rmSync, statSync, writeFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';
import { parseArgs } from 'node:util';
import { gzipSync } from 'node:zlib';

const web = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..');
const { values, positionals } = parseArgs({ allowPositionals: true, options: { depfile: { type: 'string' } } });
if (positionals.length !== 1) {
  console.error('usage: node web/tools/build.mjs OUT_DIR [--depfile FILE]');
  process.exit(2);
}
const out = path.resolve(positionals[0]);
if (out === web || web.startsWith(out + path.sep) || out.startsWith(web + path.sep)) {
  console.error(`build.mjs: the output folder ${out} must lie outside ${web}`);
  process.exit(2);
}

let esbuild;
try {
  esbuild = await import('esbuild');
} catch {
  console.error(`build.mjs: esbuild is missing from ${web}/node_modules: run \`npm ci\` in web/ (scripts/setup does)`);
  process.exit(1);
}

// Not part of the site: the packages (bundled), the build and the npm manifests.
const NOT_COPIED = new Set(['node_modules', 'tools', 'package.json', 'package-lock.json']);
const TEXT = new Set(['.html', '.js', '.mjs', '.css', '.svg', '.json', '.map', '.txt', '.md', '.csv', '.xml', '.urdf']);
const HASH_LENGTH = 16;

const inputs = new Set([path.join(web, 'index.html'), path.join(web, 'package-lock.json'), web]);
const files = new Map();  // what the output folder will hold: relative name -> bytes

const contentHash = (bytes) => createHash('sha256').update(bytes).digest('hex').slice(0, HASH_LENGTH);
const local = (href) => !/^([a-z][a-z0-9+.-]*:|\/\/|\/)/i.test(href);  // relative to the page

const write = (relative, bytes) => files.set(relative.split(path.sep).join('/'), bytes);

// esbuild's outputs for one build, written under their content-hashed names; returns the name of
// the one whose extension is `ext` (relative to the page).
function writeHashed(result, base, ext) {
  for (const input of Object.keys(result.metafile.inputs)) {
    if (!input.startsWith('<')) inputs.add(path.resolve(web, input));  // '<stdin>' is not a file
  }
  let main;
  for (const file of result.outputFiles) {
    const fileExt = path.extname(file.path);
    if (fileExt === ext) {
      main = `assets/${base}.${contentHash(file.contents)}${ext}`;
      write(main, file.contents);
    } else {
      write(path.relative(out, file.path), file.contents);  // assets a stylesheet names, by esbuild's hash
    }
  }
  return main;
}

const common = {
  absWorkingDir: web,
  bundle: true,
  minify: true,
  write: false,
  metafile: true,
  outdir: out,
  logLevel: 'warning',
  legalComments: 'eof',
};

let html = readFileSync(path.join(web, 'index.html'), 'utf8');

// The modules: each local module script, bundled.
const scripts = [...html.matchAll(/<script\b[^>]*\btype="module"[^>]*\bsrc="([^"]+)"[^>]*><\/script>/g)]
  .filter((m) => local(m[1]));
if (scripts.length === 0) throw new Error('index.html has no local <script type="module" src>');
for (const [tag, src] of scripts) {
  const result = await esbuild.build({
    ...common,
    entryPoints: [src],
    format: 'esm',
    target: 'es2022',
    // A stylesheet a module imports would be a second output; the page has none.
    loader: { '.js': 'js' },
  });
  const name = writeHashed(result, path.basename(src, path.extname(src)), '.js');
  html = html.replace(tag, tag.replace(`src="${src}"`, `src="${name}"`));
}

// The stylesheets, in the page's order, as one.
const sheetLinks = [...html.matchAll(/[ \t]*<link\b[^>]*\brel="stylesheet"[^>]*>[ \t]*\n?/g)]
  .map((m) => ({ tag: m[0], href: /\bhref="([^"]+)"/.exec(m[0])?.[1] }))
  .filter((link) => link.href && local(link.href));
if (sheetLinks.length > 0) {
  const result = await esbuild.build({
    ...common,
    stdin: { contents: sheetLinks.map((l) => `@import ${JSON.stringify(`./${l.href}`)};`).join('\n'), resolveDir: web, loader: 'css' },
    assetNames: 'assets/[name].[hash]',
    loader: Object.fromEntries(['.svg', '.png', '.jpg', '.jpeg', '.gif', '.webp', '.woff', '.woff2'].map((e) => [e, 'file'])),
  });
  const name = writeHashed(result, 'style', '.css');
  html = html.replace(sheetLinks[0].tag, sheetLinks[0].tag.replace(`href="${sheetLinks[0].href}"`, `href="${name}"`));
  for (const link of sheetLinks.slice(1)) html = html.replace(link.tag, '');
}

// What the bundle replaces, and what is said of the source page only.
html = html
  .replace(/[ \t]*<script type="importmap">[\s\S]*?<\/script>[ \t]*\n?/g, '')
  .replace(/[ \t]*<link\b[^>]*\brel="modulepreload"[^>]*>[ \t]*\n?/g, '')
  .replace(/[ \t]*<!--[\s\S]*?-->[ \t]*\n?/g, '');
if (/node_modules\//.test(html)) throw new Error('the built index.html still names node_modules/');

// The policy: script-src allows the inline scripts left, by their hash, and nothing else inline.
const inline = [...html.matchAll(/<script\b(?![^>]*\bsrc=)[^>]*>([\s\S]*?)<\/script>/g)]
  .map((m) => `'sha256-${createHash('sha256').update(m[1]).digest('base64')}'`);
html = html.replace(/(<meta http-equiv="Content-Security-Policy" content="[^"]*?script-src )([^;"]*)/, (_, head) => `${head}${["'self'", ...inline].join(' ')}`);

write('index.html', html);

// Every other file of web/, as it is; the ones bundled are left out.
const bundledSheets = new Set(sheetLinks.map((l) => path.resolve(web, l.href)));
function copyTree(dir) {
  for (const entry of readdirSync(dir, { withFileTypes: true })) {
    if (entry.name.startsWith('.')) continue;
    const file = path.join(dir, entry.name);
    if (dir === web && (NOT_COPIED.has(entry.name) || entry.name === 'index.html')) continue;
    if (entry.isDirectory()) {
      inputs.add(file);
      copyTree(file);
    } else if (entry.isFile() && !inputs.has(file) && !bundledSheets.has(file)) {
      inputs.add(file);
      write(path.relative(web, file), readFileSync(file));
    }
  }
}
copyTree(web);

// The gzip forms, each beside its file when smaller (mtime 0 in the header: the same bytes each build).
for (const [relative, bytes] of [...files]) {
  if (!TEXT.has(path.extname(relative))) continue;
  const gz = gzipSync(bytes, { level: 9 });
  if (gz.length < bytes.length) files.set(`${relative}.gz`, gz);
}

rmSync(out, { recursive: true, force: true });
// index.html last: it is the output CMake and the depfile name, so it must be the newest file.
for (const [relative, bytes] of [...files].sort(([a], [b]) => (a === 'index.html') - (b === 'index.html'))) {
  const file = path.join(out, relative);
  mkdirSync(path.dirname(file), { recursive: true });
  writeFileSync(file, bytes);
}

if (values.depfile) {
  const escape = (p) => p.replace(/([ #$])/g, '\\$1');
  writeFileSync(values.depfile, `${escape(path.join(out, 'index.html'))}: ${[...inputs].filter((f) => existsSync(f)).sort().map(escape).join(' \\\n  ')}\n`);
}

const size = (relative) => statSync(path.join(out, relative)).size;
for (const relative of [...files.keys()].filter((r) => r.startsWith('assets/') && !r.endsWith('.gz'))) {
  console.log(`build.mjs: ${relative} ${size(relative)} bytes` + (files.has(`${relative}.gz`) ? `, ${size(`${relative}.gz`)} gzipped` : ''));
}
console.log(`build.mjs: ${files.size} files in ${out}`);
