#!/usr/bin/env bash
# One bad-input (or good-input) case of a command-line tool; see spot_add_cli_test() in
# spot_package.cmake. Checks the exact exit code, stderr/stdout patterns, that the listed
# outputs do not exist afterwards, that the listed files kept their contents (nothing clobbered),
# that no temporary file is left in the case's folder and that no sanitizer report was printed.
#
#   spot_cli_case.sh --dir D --expect N [--stderr ERE] [--stdout ERE] [--absent F]... [--keep F]...
#                    [--copy SRC DST]... [--tmpfs SIZE] -- command args...
#
# D is emptied first. --keep F: F (if it does not exist after the copies, it is created with
# known contents) must have the same bytes afterwards. --tmpfs SIZE: the command runs in a private
# mount namespace with a tmpfs of SIZE mounted at D/full and filled up (a full disk); --keep files
# under D/full are put there before the filling; afterwards D/full's contents (the filler
# removed) are copied to D/after/ and checked there. Without permission to mount, the case
# prints "SKIPPED: ..." (CTest's SKIP_REGULAR_EXPRESSION).
set -u
dir="" expect="" stderr_re="" stdout_re="" tmpfs=""
absent=() keep=() copies=()
while [ $# -gt 0 ]; do
  case "$1" in
    --dir) dir=$2; shift 2 ;;
    --expect) expect=$2; shift 2 ;;
    --stderr) stderr_re=$2; shift 2 ;;
    --stdout) stdout_re=$2; shift 2 ;;
    --absent) absent+=("$2"); shift 2 ;;
    --keep) keep+=("$2"); shift 2 ;;
    --copy) copies+=("$2" "$3"); shift 3 ;;
    --tmpfs) tmpfs=$2; shift 2 ;;
    --) shift; break ;;
    *) echo "spot_cli_case.sh: unknown argument $1" >&2; exit 2 ;;
  esac
done
[ -n "$dir" ] && [ -n "$expect" ] && [ $# -gt 0 ] || { echo "spot_cli_case.sh: need --dir, --expect and a command" >&2; exit 2; }
fail() { echo "FAILED: $*"; exit 1; }

rm -rf "$dir" && mkdir -p "$dir" || fail "cannot create $dir"
if [ -n "$tmpfs" ]; then mkdir -p "$dir/full" "$dir/after" "$dir/pre"; fi
for ((i = 0; i < ${#copies[@]}; i += 2)); do
  mkdir -p "$(dirname "${copies[i+1]}")" && cp "${copies[i]}" "${copies[i+1]}" || fail "cannot copy ${copies[i]}"
done
declare -A sums
for f in "${keep[@]}"; do
  target=$f
  if [ -n "$tmpfs" ] && [[ "$f" == "$dir/full/"* ]]; then target="$dir/pre/${f#"$dir/full/"}"; fi
  [ -e "$target" ] || { mkdir -p "$(dirname "$target")"; echo "old contents of $(basename "$f")" > "$target"; }
  sums[$f]=$(md5sum < "$target")
done

out="$dir.stdout" err="$dir.stderr"
if [ -n "$tmpfs" ]; then
  # A mount namespace with a tmpfs must be possible at all: in a chroot (the fresh-machine check)
  # or a container, `unshare -m` fails ("cannot change root filesystem propagation") before
  # anything runs. The probe's namespace ends at once, and its mount with it.
  # shellcheck disable=SC2016
  if ! unshare -m bash -c 'mount -t tmpfs -o size=64k spot_cli_probe "$1"' spot_cli_probe "$dir/full" \
      > /dev/null 2>&1; then
    echo "SKIPPED: cannot mount a tmpfs here (unshare -m / mount not permitted): full-disk case not run"
    exit 0
  fi
fi
if [ -n "$tmpfs" ]; then
  # shellcheck disable=SC2016
  unshare -m bash -c '
    d=$1; size=$2; shift 2
    mount -t tmpfs -o size="$size" spot_cli_full "$d/full" 2>/dev/null || exit 77
    cp -a "$d/pre/." "$d/full/"
    cat /dev/zero > "$d/full/filler" 2>/dev/null
    "$@"; rc=$?
    rm -f "$d/full/filler"
    cp -a "$d/full/." "$d/after/"
    exit $rc' spot_cli_case "$dir" "$tmpfs" "$@" > "$out" 2> "$err"
  rc=$?
  if [ "$rc" -eq 77 ] && [ "$expect" != 77 ]; then
    echo "SKIPPED: cannot mount a tmpfs here (unshare -m / mount not permitted): full-disk case not run"
    exit 0
  fi
else
  "$@" > "$out" 2> "$err"
  rc=$?
fi
echo "command: $*"
echo "exit code: $rc"
echo "--- stdout (first 40 lines, 2000 characters each)"; head -n 40 "$out" | cut -c1-2000
echo "--- stderr (first 40 lines, 2000 characters each)"; head -n 40 "$err" | cut -c1-2000

map() {  # a path as seen after the run (D/full/x -> D/after/x with --tmpfs)
  if [ -n "$tmpfs" ] && [[ "$1" == "$dir/full/"* ]]; then echo "$dir/after/${1#"$dir/full/"}"; else echo "$1"; fi
}
[ "$rc" = "$expect" ] || fail "expected exit code $expect, got $rc"
if grep -q -E "ERROR: (AddressSanitizer|LeakSanitizer)|runtime error: " "$err"; then fail "sanitizer report on stderr"; fi
if [ "$expect" != 0 ]; then
  [ -s "$err" ] || fail "a failing run must explain itself on stderr"
fi
# Messages stay short whatever the input held (a 10 MB stone name is not echoed).
[ "$(stat -c %s "$err")" -le 65536 ] || fail "stderr is $(stat -c %s "$err") bytes long (more than 64 KiB)"
if [ -n "$stderr_re" ] && ! grep -q -E -- "$stderr_re" "$err"; then fail "stderr does not match: $stderr_re"; fi
if [ -n "$stdout_re" ] && ! grep -q -E -- "$stdout_re" "$out"; then fail "stdout does not match: $stdout_re"; fi
for f in "${absent[@]}"; do
  p=$(map "$f"); [ ! -e "$p" ] || fail "$f exists after the run (partial or unwanted output)"
done
for f in "${keep[@]}"; do
  p=$(map "$f")
  [ -e "$p" ] || fail "$f was removed"
  [ "$(md5sum < "$p")" = "${sums[$f]}" ] || fail "$f was changed (clobbered)"
done
temps=$(find "$dir" -name '*.tmp-*' -o -name '*.tmp.*' | head -n 5)
[ -z "$temps" ] || fail "temporary files left behind: $temps"
echo "PASSED"
