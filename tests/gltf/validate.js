// Validates glTF files with the Khronos glTF validator (npm gltf-validator), offline.
// usage: node validate.js FILE...   exit 0 when every file has 0 errors, 1 otherwise.
// External resources (buffers, images beside a .gltf) are read from the file's directory.
'use strict';
const fs = require('fs');
const path = require('path');
const validator = require('gltf-validator');

async function validate(file) {
  const bytes = new Uint8Array(fs.readFileSync(file));
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    externalResourceFunction: (uri) =>
      new Promise((resolve, reject) => {
        fs.readFile(path.join(path.dirname(file), decodeURIComponent(uri)), (err, data) =>
          err ? reject(err.toString()) : resolve(new Uint8Array(data)));
      }),
  });
  const errors = report.issues.numErrors;
  const shown = report.issues.messages.filter((m) => m.severity === 0).slice(0, 5)
      .map((m) => `  ${m.code} at ${m.pointer}: ${m.message}`).join('\n');
  console.log(`${file}: ${errors} errors, ${report.issues.numWarnings} warnings` +
              (shown ? '\n' + shown : ''));
  return errors;
}

(async () => {
  const files = process.argv.slice(2);
  if (files.length === 0) {
    console.error('validate.js: no files given');
    process.exit(1);
  }
  let failed = 0;
  for (const f of files) if ((await validate(f)) > 0) ++failed;
  process.exit(failed > 0 ? 1 : 0);
})().catch((e) => {
  console.error(e);
  process.exit(1);
});
