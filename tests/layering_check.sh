#!/usr/bin/env bash
# Dependencies flow one way (docs/architecture.md): every folder of the library may
# include only itself and the layers below it; plots/ is Python reading output files.
#   model <- sim <- {contact, control} ; model <- perception ; all <- experiments ; all <- python
#   (python/: the Python module's bindings, a top layer beside experiments)
# Usage: bash tests/layering_check.sh [ROOT]; exit 1 and the offending lines on a violation.
#        bash tests/layering_check.sh --self-test [ROOT]: the check catches an injected violation.
set -u
if [ "${1:-}" = "--self-test" ]; then
  # the check must fail on an upward include: inject one into a copy of the layers
  src=${2:-.}
  tmp=$(mktemp -d)
  trap 'rm -rf "$tmp"' EXIT
  for d in model sim contact control perception experiments python; do cp -r "$src/$d" "$tmp/"; done
  bash "$0" "$tmp" >/dev/null || { echo "self-test: the clean copy fails"; exit 1; }
  echo '#include "experiments/config.h"' >> "$tmp/contact/spring_damper.h"
  if bash "$0" "$tmp" | grep -q "spring_damper.h"; then echo "self-test ok: an upward include is caught"; exit 0; fi
  echo "self-test: an upward include (contact -> experiments) was not caught"; exit 1
fi
root=${1:-.}
fail=0
declare -A allowed=(
  [model]="model"
  [sim]="sim|model"
  [contact]="contact|sim|model"
  [control]="control|sim|model"
  [perception]="perception|model"
  [experiments]="experiments|contact|control|perception|sim|model"
  [python]="python|experiments|contact|control|perception|sim|model"
)
layers="model sim contact control perception experiments python"
for dir in $layers; do
  [ -d "$root/$dir" ] || { echo "layering: no folder $dir/"; fail=1; continue; }
  # every project include ("folder/file.h") whose folder is a layer not allowed here
  hits=$(grep -rnE '#include "[a-z_]+/' "$root/$dir" --include=*.h --include=*.cpp |
         grep -E "#include \"($(echo $layers | tr ' ' '|'))/" |
         grep -vE "#include \"(${allowed[$dir]})/")
  if [ -n "$hits" ]; then echo "layering violation in $dir/ (may include: ${allowed[$dir]}):"; echo "$hits"; fail=1; fi
done
# a library folder that is not a declared layer is a layer nobody placed
for d in "$root"/*/; do
  d=$(basename "$d")
  if ls "$root/$d"/*.cpp >/dev/null 2>&1 && ! [[ " $layers tests bench " == *" $d "* ]]; then
    echo "layering: $d/ holds C++ sources but is not a declared layer"; fail=1
  fi
done
[ $fail -eq 0 ] && echo "layering ok"
exit $fail
