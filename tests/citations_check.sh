#!/usr/bin/env bash
# Citations must resolve inside the repository. Fails, listing file:line, when
# a tracked file other than docs/references.md (the README and the docs/ pages
# included)
#  - cites something that does not exist here: an OCR text by number
#    ("seed 0NN", "seed §"), the notes kept next to them ("reference README",
#    "reference §N") or an external tracker ("issue N"); cite the paper by its
#    key instead, or say in words what the issue was;
#  - uses a citation key in brackets, e.g. [Barrett2013], that has no
#    "### [Key]" entry in docs/references.md.
set -u
root=${1:-.}
refs="$root/docs/references.md"
self=tests/citations_check.sh
# Bracketed tokens shaped like keys that are not citations (Python literals).
not_keys='None|True|False'
fail=0

if [ ! -f "$refs" ]; then echo "citations: $refs is missing"; exit 1; fi

files() {  # tracked files (NUL-separated) but docs/references.md and this script
  if git -C "$root" rev-parse --is-inside-work-tree >/dev/null 2>&1; then
    git -C "$root" ls-files -z -- . ':!docs/references.md' ":!$self"
  else
    (cd "$root" && find . -path ./.git -prune -o -path './build*' -prune -o -type f ! -path ./docs/references.md \
      ! -path "./$self" -print0 | sed -z 's|^\./||')
  fi
}

hits=$(cd "$root" && files | xargs -0 grep -nIisE \
  '\bseed ?0[0-9]{2}|\bseed ?§|reference README|\breference ?§ ?[0-9]|\bissue ?#?[0-9]+')
if [ -n "$hits" ]; then
  echo "citations that do not resolve (cite a key from docs/references.md, or describe the issue):"
  echo "$hits"
  fail=1
fi

known=$(grep -oE '^### \[[A-Za-z0-9]+\]' "$refs" | sed -E 's/^### \[(.*)\]$/\1/')
unknown=$(cd "$root" && files | xargs -0 grep -noIsE '\[[A-Z][A-Za-z0-9]*[a-z0-9][A-Za-z0-9]*\]\(?' |
  grep -vE '\]\($' |
  while IFS= read -r hit; do
    key=${hit##*\[}; key=${key%]}
    if ! grep -qxE "$not_keys" <<<"$key" && ! grep -qxF "$key" <<<"$known"; then
      echo "${hit%:*}: [$key] has no entry in docs/references.md"
    fi
  done)
if [ -n "$unknown" ]; then
  echo "unknown citation keys:"
  echo "$unknown"
  fail=1
fi

[ $fail -eq 0 ] && echo "citations ok ($(wc -l <<<"$known") keys in docs/references.md)"
exit $fail
