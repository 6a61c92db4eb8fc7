#!/usr/bin/env bash
# Fuzz the expression parser and the scene loader with cargo-fuzz (libFuzzer, nightly Rust).
#   bash scripts/fuzz.sh [SECONDS_PER_TARGET]   (default 600)
# Seeds come from tests/fixtures (good and bad scenes). Crashes land in
# rust/fuzz/artifacts/<target>/; turn each into a regression unit test.
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${1:-600}
command -v cargo-fuzz >/dev/null || cargo install cargo-fuzz --locked || cargo install cargo-fuzz
rustup toolchain list | grep -q '^nightly' || rustup toolchain install nightly --profile minimal
seeds=rust/fuzz/seeds
mkdir -p "$seeds/scene" "$seeds/expr"
cp tests/fixtures/*.json tests/fixtures/presets/*.json tests/fixtures/bad/*.json "$seeds/scene/" 2>/dev/null || true
rm -f "$seeds/scene/expect.json"
printf 'x^2 + y^2 + z^2 - r^2' >"$seeds/expr/sphere"
printf 'x*sin(z/0.3) - y*cos(z/0.3)' >"$seeds/expr/helicoid"
printf 'atan2(y, x) + pow(abs(a), 2.5) - ln(1 + exp(-z))^-2' >"$seeds/expr/mix"
for t in expr scene; do
  mkdir -p "rust/fuzz/corpus/$t"
  echo "fuzz: $t for $secs s"
  cargo +nightly fuzz run --fuzz-dir rust/fuzz "$t" "rust/fuzz/corpus/$t" "$seeds/$t" -- \
    -max_total_time="$secs" -max_len=4096 -timeout=10 -rss_limit_mb=2048
done
