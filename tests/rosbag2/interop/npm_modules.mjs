// Loads the npm packages of package.json from the directory that setup.sh installed them into.
//
// The packages live outside the source tree (setup.sh NPM_DIR, typically in the build tree), so
// they cannot be found by Node's usual lookup from this file, and ES modules ignore NODE_PATH.
// The directory is given by the environment variable KESTREL_NPM_DIR (the NPM_DIR of setup.sh);
// createRequire() anchored in it resolves every package from KESTREL_NPM_DIR/node_modules and
// nowhere else. All of these packages ship CommonJS builds, so require() is enough.

import { createRequire } from "node:module";
import { existsSync } from "node:fs";
import { join, resolve } from "node:path";

export async function loadModules() {
  const dir = process.env.KESTREL_NPM_DIR;
  if (!dir) {
    throw new Error("KESTREL_NPM_DIR is not set: point it at the NPM_DIR given to setup.sh");
  }
  const npmDir = resolve(dir);
  if (!existsSync(join(npmDir, "node_modules"))) {
    throw new Error(`${npmDir}/node_modules does not exist: run setup.sh ${npmDir} first`);
  }
  const require = createRequire(join(npmDir, "package.json"));
  const mcap = require("@mcap/core");
  const rosmsg = require("@foxglove/rosmsg");
  const ros2 = require("@foxglove/rosmsg2-serialization");
  const zstd = require("@foxglove/wasm-zstd");
  const lz4Decompress = require("@foxglove/wasm-lz4");
  const lz4js = require("lz4js");
  const initSqlJs = require("sql.js");
  const yaml = require("yaml");
  await zstd.isLoaded;
  await lz4Decompress.isLoaded;
  const SQL = await initSqlJs();
  return { mcap, rosmsg, ros2, zstd, lz4Decompress, lz4js, SQL, yaml };
}
