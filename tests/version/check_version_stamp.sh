#!/bin/sh
# The commit both binaries report is the source tree's commit now, with -dirty while tracked
# files differ from it. A stamp taken only at configure time goes stale at the next commit and
# credits every result to a commit the worker was not built from.
# Usage: check_version_stamp.sh BIN_DIR SOURCE_DIR
set -eu
bin=$1
src=$2
if ! git -C "$src" rev-parse --git-dir > /dev/null 2>&1; then
  echo "skipped: $src is not a git work tree"
  exit 77
fi
want=$(git -C "$src" rev-parse --short=12 HEAD)
if [ -n "$(git -C "$src" status --porcelain --untracked-files=no)" ]; then
  want="$want-dirty"
fi
status=0
for b in jamlab jamlab-worker; do
  got=$("$bin/$b" --version)
  case "$got" in
    *"($want)"* | *"($want,"*) echo "$b: $got" ;;
    *) echo "$b reports '$got', but the source tree is at $want"; status=1 ;;
  esac
done
exit $status
