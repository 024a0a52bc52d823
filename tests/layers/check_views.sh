#!/usr/bin/env bash
# A layer's view of the tree (cmake/JamlabLayers.cmake) must refuse an include from the layer
# above and accept one from below: compiled here against the store layer's view, as the build
# compiles store/*.cpp.
#   check_views.sh CXX LAYERS_DIR
set -euo pipefail
cxx=$1 layers=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
view="$layers/jamlab_orch_store"
printf '#include "db/db.hpp"\n' > "$tmp/down.cpp"
printf '#include "exec/executor.hpp"\n' > "$tmp/up.cpp"
"$cxx" -std=c++20 -fsyntax-only -I "$view" "$tmp/down.cpp" ||
  { echo "store's view refused db/, the layer below it" >&2; exit 1; }
if "$cxx" -std=c++20 -fsyntax-only -I "$view" "$tmp/up.cpp" 2> "$tmp/up.err"; then
  echo "store's view accepted exec/executor.hpp, an upward include" >&2
  exit 1
fi
grep -q "exec/executor.hpp" "$tmp/up.err" ||
  { echo "the upward include failed for another reason:" >&2; cat "$tmp/up.err" >&2; exit 1; }
echo "store sees db/ and not exec/"
