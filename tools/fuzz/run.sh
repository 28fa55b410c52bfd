#!/usr/bin/env bash
# Runs one libFuzzer target (tools/fuzz/README.md):
#
#   tools/fuzz/run.sh TARGET SECONDS [libFuzzer arguments...]
#   tools/fuzz/run.sh all SECONDS [libFuzzer arguments...]    # every target, SECONDS each
#   tools/fuzz/run.sh list                                    # the targets
#
# Installs clang if it is missing, builds TARGET_fuzzer with the CMake preset `fuzz` (build/fuzz),
# makes the seeds from the repository's files (build/fuzz/seeds/TARGET) and runs the fuzzer for
# SECONDS on its working corpus build/fuzz/corpus/TARGET (kept between runs). Findings go to
# build/fuzz/artifacts/TARGET/, the log to build/fuzz/logs/TARGET.log; the end prints libFuzzer's
# final figures (executions, coverage, features, corpus). Exit status: 0 without a finding.
set -euo pipefail

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
cd "$ROOT"
TARGETS=(scene_loader gmsh vtk_legacy vtk_xml obj obj_assimp stl ply urdf lcm)
BUILD=build/fuzz

usage() {
  echo "usage: tools/fuzz/run.sh TARGET|all SECONDS [libFuzzer arguments...]" >&2
  echo "targets: ${TARGETS[*]}" >&2
  exit 2
}

[[ $# -ge 1 ]] || usage
if [[ $1 == list ]]; then
  printf '%s\n' "${TARGETS[@]}"
  exit 0
fi
[[ $# -ge 2 && $2 =~ ^[0-9]+$ ]] || usage
TARGET=$1
SECONDS_TO_RUN=$2
shift 2
if [[ $TARGET != all ]] && ! printf '%s\n' "${TARGETS[@]}" | grep -qx -- "$TARGET"; then
  echo "unknown target '$TARGET'" >&2
  usage
fi

# --- clang with libFuzzer (Debian 12: clang 14, libFuzzer in libclang-rt-14-dev) ---------------
libfuzzer_links() {
  local dir
  dir=$(mktemp -d)
  printf '%s\n' '#include <cstddef>' '#include <cstdint>' \
    'extern "C" int LLVMFuzzerTestOneInput(const uint8_t*, size_t) { return 0; }' >"$dir/t.cc"
  clang++ -fsanitize=fuzzer,address,undefined "$dir/t.cc" -o "$dir/t" >/dev/null 2>&1
  local status=$?
  rm -rf "$dir"
  return $status
}
if ! command -v clang++ >/dev/null 2>&1 || ! libfuzzer_links; then
  echo "== installing clang (libFuzzer)"
  SUDO=""
  [[ $(id -u) -eq 0 ]] || SUDO=sudo
  $SUDO apt-get install -y clang libclang-rt-14-dev >/dev/null ||
    { $SUDO apt-get update >/dev/null && $SUDO apt-get install -y clang libclang-rt-14-dev >/dev/null; }
  libfuzzer_links || { echo "clang++ -fsanitize=fuzzer does not link" >&2; exit 1; }
fi

# --- build --------------------------------------------------------------------------------------
export CCACHE_BASEDIR=$ROOT CCACHE_NOHASHDIR=1
build_targets() {
  # HAYSTACK_FUZZ_BUILD=0: run the fuzzers as they are built (a campaign while the sources change).
  [[ ${HAYSTACK_FUZZ_BUILD:-1} == 0 ]] && return 0
  cmake --preset fuzz >/dev/null
  cmake --build --preset fuzz -j 1 --target "$@"
}

# --- seeds --------------------------------------------------------------------------------------
# Files of the repository, by extension, up to 256 kB (larger ones only slow the fuzzer; libFuzzer
# cuts inputs to -max_len anyway).
copy_files() {  # copy_files DEST EXTENSION...
  local dest=$1
  shift
  local ext
  for ext in "$@"; do
    find scenes tests/data -type f -name "*.$ext" -size -256k -print0 |
      while IFS= read -r -d '' f; do
        cp "$f" "$dest/$(echo "${f%.*}" | tr '/' '_').$ext"
      done
  done
}

# The scenes written inline in the tests (raw strings holding a <Node>).
test_scenes() {  # test_scenes DEST
  perl -0777 -e '
    my $dest = shift; my $n = 0;
    for my $file (@ARGV) {
      open my $in, "<", $file or next; local $/; my $text = <$in>;
      while ($text =~ /R"\((.*?)\)"/sg) {
        my $s = $1; next unless $s =~ /<Node/;
        open my $out, ">", sprintf("%s/test_scene_%04d.scn", $dest, $n++) or die; print $out $s;
      }
    }' "$1" $(find tests -name '*.cc' -o -name '*.h')
}

# A dictionary of the scene syntax: the components' class names and attribute names.
scene_dictionary() {  # scene_dictionary FILE
  {
    printf '"%s"\n' '<Node' '</Node>' '/>' '="' '"' '@' '@../' 'name="' 'template="' 'Vec3d' \
      'Rigid3d' 'true' 'false' '0' '1' '-1' '1e300' 'nan' 'inf' '1e-300'
    grep -rhoE '(add(<[^(]*>)?|addAlias|addIgnored)\("[A-Za-z0-9_]+"' components |
      sed -E 's/.*\("([A-Za-z0-9_]+)"/\1/' | sort -u | sed 's/.*/"<&"/'
    grep -rhoE 'this,[[:space:]]*"[A-Za-z0-9_]+"' components framework |
      sed -E 's/.*"([A-Za-z0-9_]+)"/\1/' | sort -u | sed 's/.*/" &=\\""/'
  } >"$1"
}

make_seeds() {  # make_seeds TARGET DEST
  local target=$1 dest=$2
  rm -rf "$dest"
  mkdir -p "$dest"
  case $target in
    scene_loader) copy_files "$dest" scn xml; test_scenes "$dest" ;;
    gmsh) copy_files "$dest" msh ;;
    vtk_legacy) copy_files "$dest" vtk ;;
    vtk_xml) copy_files "$dest" vtu vtp ;;
    obj | obj_assimp) copy_files "$dest" obj ;;
    stl) copy_files "$dest" stl ;;
    ply) copy_files "$dest" ply ;;
    urdf) copy_files "$dest" urdf ;;
    lcm) "$BUILD/tools/fuzz/fuzz_lcm_seeds" "$dest" ;;
  esac
  if [[ -d tests/data/fuzz/$target ]]; then
    cp tests/data/fuzz/"$target"/* "$dest"/ 2>/dev/null || true
  fi
}

max_len_of() {
  case $1 in
    urdf) echo 16384 ;;
    *) echo 65536 ;;
  esac
}

# --- run ----------------------------------------------------------------------------------------
SUMMARY=()
run_one() {  # run_one TARGET SECONDS [args...]
  local target=$1 seconds=$2
  shift 2
  local corpus=$BUILD/corpus/$target seeds=$BUILD/seeds/$target
  local artifacts=$BUILD/artifacts/$target log=$BUILD/logs/$target.log
  mkdir -p "$corpus" "$artifacts" "$BUILD/logs" "$BUILD/dict"
  make_seeds "$target" "$seeds"
  local dict=()
  if [[ $target == scene_loader ]]; then
    scene_dictionary "$BUILD/dict/scene_loader.dict"
    dict=(-dict="$BUILD/dict/scene_loader.dict")
  elif [[ -f tools/fuzz/dict/${target%_assimp}.dict ]]; then
    dict=(-dict=tools/fuzz/dict/${target%_assimp}.dict)
  fi
  echo "== $target: ${seconds} s, seeds $(ls "$seeds" | wc -l), corpus $(ls "$corpus" | wc -l)"
  local status=0
  ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=0} \
    LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$ROOT/tests/lsan.supp} \
    UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1} \
    "$BUILD/tools/fuzz/${target}_fuzzer" -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=2048 -max_len="$(max_len_of "$target")" -print_final_stats=1 \
    -artifact_prefix="$artifacts/" "${dict[@]}" "$@" "$corpus" "$seeds" >"$log" 2>&1 || status=$?
  local done_line stats
  done_line=$(grep -E '^#[0-9]+[[:space:]]+(DONE|pulse|NEW|REDUCE|INITED)' "$log" | tail -1 || true)
  stats=$(grep -E '^stat::(number_of_executed_units|average_exec_per_sec|new_units_added|peak_rss_mb)' "$log" |
    sed 's/^stat:://' | tr '\n' ' ' || true)
  echo "   $done_line"
  echo "   $stats"
  echo "   corpus now $(ls "$corpus" | wc -l) files; log $log"
  if [[ $status -ne 0 ]]; then
    echo "   FINDING (exit $status): $(grep -E '^(==[0-9]+==ERROR|SUMMARY|.*runtime error)' "$log" | head -2 | tr '\n' ' ')"
    echo "   input: $(grep -oE "Test unit written to [^ ]+" "$log" | tail -1 | sed 's/Test unit written to //')"
  fi
  SUMMARY+=("$target exit=$status $done_line")
  return $status
}

if [[ $TARGET == all ]]; then
  build_targets $(printf '%s_fuzzer ' "${TARGETS[@]}") fuzz_lcm_seeds
  overall=0
  for t in "${TARGETS[@]}"; do run_one "$t" "$SECONDS_TO_RUN" "$@" || overall=1; done
  echo "== summary"
  printf '   %s\n' "${SUMMARY[@]}"
  exit $overall
fi
extra=()
[[ $TARGET == lcm ]] && extra=(fuzz_lcm_seeds)
build_targets "${TARGET}_fuzzer" "${extra[@]}"
run_one "$TARGET" "$SECONDS_TO_RUN" "$@"
