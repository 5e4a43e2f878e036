#!/usr/bin/env node
// Runs the Khronos glTF-Validator (npm package gltf-validator, pinned in
// package.json / package-lock.json) on each file named on the command line.
//
//   node tools/gltf-validator/validate.mjs FILE [FILE...]
//
// For each file: one summary line, then every message with its severity, code
// and JSON pointer (or byte offset). Exit status:
//   0  every file validated with no errors and no warnings (infos and hints are
//      printed but allowed);
//   1  some file has errors or warnings, or is not glTF/GLB at all;
//   2  usage or I/O problem (no arguments, a file that cannot be read, the
//      validator package not installed: run tools/setup.sh).
// External resources of a .gltf (or .glb) are read relative to the model's
// folder, so their contents are validated too.

import { readFile } from 'node:fs/promises';
import path from 'node:path';
import process from 'node:process';

const prog = 'validate.mjs';
const usage = `usage: node tools/gltf-validator/validate.mjs FILE [FILE...]`;

const args = process.argv.slice(2);
if (args.length === 0 || args.includes('-h') || args.includes('--help')) {
  const help = args.length !== 0;
  (help ? console.log : console.error)(usage);
  process.exit(help ? 0 : 2);
}
for (const a of args) {
  if (a.startsWith('-')) {
    console.error(`${prog}: error: unknown option '${a}'\n${usage}`);
    process.exit(2);
  }
}

let validator;
try {
  validator = await import('gltf-validator');
} catch (e) {
  console.error(`${prog}: error: cannot load the gltf-validator package (${e.code ?? e.message}); ` +
                `run tools/setup.sh, or npm ci --prefix tools/gltf-validator`);
  process.exit(2);
}

// The validator reports severities as numbers.
const severityName = ['error', 'warning', 'info', 'hint'];

// Reads a resource the model refers to, relative to the model's own folder.
// Only relative file references are followed; data: URIs never reach here (the
// validator decodes them itself).
function externalResources(modelPath) {
  const base = path.dirname(path.resolve(modelPath));
  return async (uri) => {
    if (/^[a-zA-Z][a-zA-Z0-9+.-]*:/.test(uri) || uri.startsWith('/')) {
      throw new Error(`refusing non-relative resource URI '${uri}'`);
    }
    const file = path.resolve(base, decodeURIComponent(uri));
    return new Uint8Array(await readFile(file));
  };
}

let worst = 0; // 0 ok, 1 invalid, 2 usage/IO
const bump = (status) => { worst = Math.max(worst, status); };

for (const file of args) {
  let bytes;
  try {
    bytes = new Uint8Array(await readFile(file));
  } catch (e) {
    console.error(`${prog}: error: ${file}: cannot read: ${e.message}`);
    bump(2);
    continue;
  }

  let report;
  try {
    report = await validator.validateBytes(bytes, {
      uri: path.basename(file),
      maxIssues: 0, // unlimited
      writeTimestamp: false,
      externalResourceFunction: externalResources(file),
    });
  } catch (e) {
    // Rejected outright: the validator could not even tell glTF from GLB.
    console.log(`${file}: INVALID: validator rejected the file: ${e}`);
    bump(1);
    continue;
  }

  const issues = report.issues;
  const bad = issues.numErrors > 0 || issues.numWarnings > 0;
  const info = report.info ?? {};
  const extra = [];
  if (info.generator) extra.push(`generator "${info.generator}"`);
  if (info.totalTriangleCount !== undefined) extra.push(`${info.totalTriangleCount} triangles`);
  if (info.totalVertexCount !== undefined) extra.push(`${info.totalVertexCount} vertices`);
  console.log(`${file}: ${bad ? 'INVALID' : 'ok'}: ${issues.numErrors} errors, ` +
              `${issues.numWarnings} warnings, ${issues.numInfos} infos, ${issues.numHints} hints` +
              (extra.length ? ` (${extra.join(', ')})` : '') +
              ` [glTF-Validator ${report.validatorVersion}]`);
  for (const m of issues.messages) {
    const where = m.pointer !== undefined ? m.pointer
                : m.offset !== undefined ? `@${m.offset}` : '-';
    console.log(`  ${severityName[m.severity] ?? m.severity} ${m.code} ${where}: ${m.message}`);
  }
  if (bad) bump(1);
}

process.exit(worst);
