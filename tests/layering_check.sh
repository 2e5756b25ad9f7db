#!/usr/bin/env bash
# Dependencies flow one way: model/ includes nothing of ours; control/ and
# contact/ include only model/; plots/ is Python reading output files only.
set -u
root=${1:-.}
fail=0
check() {  # folder, forbidden-include regex
  local hits
  hits=$(grep -nE "#include \"($2)/" "$root/$1"/*.h "$root/$1"/*.cpp 2>/dev/null)
  if [ -n "$hits" ]; then echo "layering violation in $1/:"; echo "$hits"; fail=1; fi
}
check model 'control|contact|experiments'
check control 'contact|experiments'
check contact 'control|experiments'
[ $fail -eq 0 ] && echo "layering ok"
exit $fail
