#!/usr/bin/env bash
# `npm test`: set-up (including Chromium + ChromeDriver), then every test layer in order.
# Stops at the first failing step; prints one summary line per step at the end.
set -uo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
export CARGO_HOME="${CARGO_HOME:-$HOME/.cargo}"
export PATH="$ROOT/node_modules/.bin:$CARGO_HOME/bin:$HOME/.cargo/bin:$PATH"

summary=()
t_all=$(date +%s)
step() {
  local name=$1
  shift
  local t0
  t0=$(date +%s)
  printf '\n=== %s\n' "$name"
  if "$@"; then
    summary+=("PASS  $name ($(($(date +%s) - t0)) s)")
  else
    summary+=("FAIL  $name ($(($(date +%s) - t0)) s)")
    finish 1
  fi
}
finish() {
  printf '\n=== summary\n'
  printf '%s\n' "${summary[@]}"
  printf 'total %s s\n' "$(($(date +%s) - t_all))"
  exit "$1"
}

lint() {
  cargo fmt --all -- --check &&
    cargo clippy --workspace --all-targets --all-features --quiet -- -D warnings &&
    cargo clippy -p velocurve-wasm --target wasm32-unknown-unknown --all-targets --features bench,fit,gltf --quiet -- -D warnings &&
    prettier --check --log-level warn web/src web/index.html tests scripts bench vite.config.js eslint.config.js package.json &&
    eslint web/src tests bench vite.config.js eslint.config.js
}
# The pure parts of the page (request queue, frame scheduler, knot model, playback clock, view
# model, renderer classifier, formatting): node's test runner, no browser.
unit() {
  node --test --test-concurrency=2 tests/unit/
}
wasm_browser_tests() {
  local args=()
  [ -n "${CHROMEDRIVER:-}" ] && args=(--chromedriver "$CHROMEDRIVER")
  wasm-pack --log-level warn test --headless --chrome "${args[@]}" rust/wasm
}
e2e() {
  vite build --logLevel warn && node --test --test-concurrency=1 tests/e2e/
}

step "setup (toolchain, npm ci, Chromium, wasm build)" bash scripts/setup.sh --browser
step "a. unit tests of the page's pure parts (node --test tests/unit, no browser)" unit
step "b. format + lint (cargo fmt, clippy -D warnings, prettier, eslint)" lint
step "c. cargo test --workspace --all-features" cargo test --workspace --all-features --quiet
step "d. wasm-pack test --headless --chrome rust/wasm" wasm_browser_tests
step "e. vite build + browser end-to-end tests" e2e
step "f. soak: 60 s of seeded random use with worker faults (seed 1; tests/soak)" node tests/soak/soak.mjs --seconds 60 --seed 1 --shrink-seconds 120 --out "${TMPDIR:-/tmp}/velocurve-soak-failure.json"
step "g. benchmark harness smoke run (tiny sizes, no timing asserted)" node bench/run.mjs --smoke
finish 0
