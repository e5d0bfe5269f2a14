#!/usr/bin/env bash
# The README's configuration reference must be what the key tables generate.
# Usage: check_readme_reference.sh STICTIOND STICTION_SIM REPO_ROOT
set -euo pipefail
source "$3/tools/readme_reference.sh"
want=$(mktemp) have=$(mktemp)
trap 'rm -f "$want" "$have"' EXIT
readme_reference "$1" "$2" >"$want"
sed -n '/<!-- BEGIN GENERATED REFERENCE -->/,/<!-- END GENERATED REFERENCE -->/p' "$3/README.md" >"$have"
if ! diff -u "$have" "$want"; then
  echo "README.md's configuration reference is out of date: run tools/update-readme-reference" >&2
  exit 1
fi
echo "README reference: $(grep -c '^| `' "$want") keys, in sync"
