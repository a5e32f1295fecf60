// Validates glTF files with the Khronos glTF validator and prints its report summary as JSON.
// Usage: node validate_gltf.mjs FILE...   (exit code 1 if any file has errors)
import { readFile } from "node:fs/promises";
import path from "node:path";
import { createRequire } from "node:module";

const require = createRequire(process.env.BRACHIATE_NODE_MODULES
  ? path.join(path.resolve(process.env.BRACHIATE_NODE_MODULES), "x.js") : import.meta.url);
const validator = require("gltf-validator");

let failed = false;
const reports = [];
for (const file of process.argv.slice(2)) {
  const data = new Uint8Array(await readFile(file));
  const report = await validator.validateBytes(data, {
    uri: path.basename(file),
    externalResourceFunction: (uri) => readFile(path.join(path.dirname(file), decodeURIComponent(uri))).then((b) => new Uint8Array(b)),
  });
  const issues = report.issues;
  reports.push({
    file,
    errors: issues.numErrors,
    warnings: issues.numWarnings,
    infos: issues.numInfos,
    messages: issues.messages.filter((m) => m.severity <= 1).slice(0, 20),
    animationCount: report.info ? report.info.animationCount : null,
    skinCount: report.info ? report.info.hasSkins : null,
  });
  if (issues.numErrors > 0) failed = true;
}
console.log(JSON.stringify(reports, null, 1));
process.exit(failed ? 1 : 0);
