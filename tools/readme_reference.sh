# shellcheck shell=bash
# The README's generated configuration reference, from the key tables.
# readme_reference STICTIOND STICTION_SIM: print it (markers included).
readme_reference() {
  echo "<!-- BEGIN GENERATED REFERENCE -->"
  echo
  echo "### stictiond: \`/etc/stictiond/stictiond.ini\`"
  echo
  "$1" --keys-markdown | sed 's/^#### /#### /'
  echo "### stiction-sim: experiment files, \`config/experiments/*.ini\`"
  echo
  "$2" --keys-markdown
  echo "<!-- END GENERATED REFERENCE -->"
}
