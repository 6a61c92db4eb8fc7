#!/usr/bin/env bash
# One-command set-up, run by `npm start`, `npm test`, `npm run build` and `npm run bench`.
# Installs what is missing (and says so), skips what is present, then builds the wasm package.
#   --browser   also make sure Chromium and ChromeDriver are available (for the tests)
# Idempotent: a second run only checks, and rebuilds the wasm package if Rust sources changed.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD

want_browser=0
for a in "$@"; do
  case "$a" in
    --browser) want_browser=1 ;;
    *) echo "setup: unknown option $a" >&2; exit 2 ;;
  esac
done

say() { printf 'setup: %s\n' "$*"; }
fail() { printf 'setup: ERROR: %s\n' "$*" >&2; exit 1; }

export CARGO_HOME="${CARGO_HOME:-$HOME/.cargo}"
export PATH="$ROOT/node_modules/.bin:$CARGO_HOME/bin:$HOME/.cargo/bin:$PATH"

# --- Rust toolchain -----------------------------------------------------------------------
command -v cargo >/dev/null || fail "cargo not found: install Rust with rustup (https://rustup.rs), then rerun"
command -v rustup >/dev/null || fail "rustup not found: velocurve needs rustup to add the wasm32 target"
if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
  say "installing the Rust target wasm32-unknown-unknown"
  rustup target add wasm32-unknown-unknown
fi

# --- wasm-bindgen-cli, exactly the version in Cargo.lock -----------------------------------
[ -f Cargo.lock ] || cargo generate-lockfile
WB_VERSION=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock)
[ -n "$WB_VERSION" ] || fail "could not read the wasm-bindgen version from Cargo.lock"
have_wb=$(wasm-bindgen --version 2>/dev/null | awk '{print $2}' || true)
if [ "$have_wb" != "$WB_VERSION" ]; then
  say "installing wasm-bindgen-cli $WB_VERSION (found: ${have_wb:-none}); this takes ~2.5 min once"
  # --locked fails here (a pinned dependency of the CLI is not served); fall back to unlocked.
  cargo install wasm-bindgen-cli --version "$WB_VERSION" --locked \
    || cargo install wasm-bindgen-cli --version "$WB_VERSION" --force
fi

# --- wasm-pack ----------------------------------------------------------------------------
if ! command -v wasm-pack >/dev/null; then
  say "installing wasm-pack; this takes ~2 min once"
  cargo install wasm-pack --locked || cargo install wasm-pack
fi

# --- npm dependencies (pinned by package-lock.json) ---------------------------------------
command -v npm >/dev/null || fail "npm not found: install Node.js >= 20.19 with npm"
lock_hash=$(sha256sum package-lock.json | cut -d' ' -f1)
if [ ! -f node_modules/.velocurve-lock ] || [ "$(cat node_modules/.velocurve-lock)" != "$lock_hash" ]; then
  say "installing npm dependencies (npm ci)"
  npm ci --no-audit --no-fund
  echo "$lock_hash" > node_modules/.velocurve-lock
fi
# wasm-pack runs the first wasm-opt on PATH: make sure it is npm's binaryen (Debian's corrupts output).
WASM_OPT=$(command -v wasm-opt || true)
case "$WASM_OPT" in
  "$ROOT/node_modules/.bin/wasm-opt") ;;
  *) fail "wasm-opt on PATH is '$WASM_OPT', expected npm's binaryen in node_modules/.bin" ;;
esac

# --- Chromium + ChromeDriver (tests only) -------------------------------------------------
if [ "$want_browser" = 1 ]; then
  chrome="${CHROME_PATH:-}"
  if [ -z "$chrome" ]; then
    for c in /usr/bin/chromium /usr/bin/chromium-browser /usr/bin/google-chrome; do
      [ -x "$c" ] && chrome=$c && break
    done
  fi
  if [ -z "$chrome" ] || ! command -v chromedriver >/dev/null; then
    if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
      say "installing Chromium and ChromeDriver with apt-get (packages chromium, chromium-driver)"
      apt-get update -qq
      DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium chromium-driver >/dev/null
    else
      fail "the tests need Chromium and ChromeDriver. On Debian/Ubuntu run as root:
  apt-get install chromium chromium-driver
or install them yourself, put chromedriver on PATH and set CHROME_PATH=/path/to/chromium"
    fi
  fi
fi

# --- the wasm package (release), rebuilt only when Rust sources changed -------------------
PKG=web/pkg/velocurve_wasm_bg.wasm
if [ ! -f "$PKG" ] || [ -n "$(find rust Cargo.toml Cargo.lock -newer "$PKG" -type f -print -quit)" ]; then
  say "building the wasm package (wasm-pack build --release)"
  wasm-pack build rust/wasm --target web --release --out-dir ../../web/pkg --no-pack --no-typescript
  rm -f web/pkg/.gitignore
  touch "$PKG"
else
  say "wasm package is up to date"
fi
# The second module: the same crate with the features `fit` (the fastest timing within limits)
# and `gltf` (the glTF writer), loaded by the worker only when the user fits or exports glTF
# (together ~30 KiB gzip that the first view does not need).
EXTRA=web/pkg-extra/velocurve_wasm_bg.wasm
if [ ! -f "$EXTRA" ] || [ -n "$(find rust Cargo.toml Cargo.lock -newer "$EXTRA" -type f -print -quit)" ]; then
  say "building the second wasm module (wasm-pack build --release --features fit,gltf)"
  wasm-pack build rust/wasm --target web --release --out-dir ../../web/pkg-extra --no-pack --no-typescript \
    -- --features fit,gltf
  rm -f web/pkg-extra/.gitignore
  touch "$EXTRA"
else
  say "second wasm module is up to date"
fi
say "ready"
