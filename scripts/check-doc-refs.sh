#!/usr/bin/env bash
# Checks that the docs the code and the docs cite exist: every `docs/…` path in a tracked file
# names a file or folder of this repository (a path after `shared/` is the project's shared
# folder beside the checkout, not checked), so does every source path (core/…, tests/…,
# scripts/… with an extension), and every `docs/<name>.md §N` names a section whose
# heading starts with N (`## N.` or `## Na.`). Prints each broken citation as FILE:LINE and
# exits 1 if there is one. Run by .ci/run.
set -euo pipefail
cd "$(dirname "$0")/.."

broken=0
report() {
  echo "check-doc-refs: $1" >&2
  broken=1
}

mapfile -t files < <(git ls-files -- '*.cpp' '*.hpp' '*.md' '*.sh' '*.proto' '*.txt' '*.cmake' \
  '.ci/*' 'deploy/*' | grep -v '^docs/data/')

# Paths: docs/ followed by path characters, not inside a longer name, without trailing
# punctuation; a path after shared/ is skipped (grep -o reports it with that prefix).
while IFS=: read -r file line path; do
  [ -e "$path" ] || report "$file:$line cites $path, which is not in the repository"
done < <(grep -noE '(shared/|[^A-Za-z0-9_./-]|^)docs/[A-Za-z0-9_./-]+' "${files[@]}" |
  grep -v ':shared/docs/' |
  sed -E 's/^([^:]*):([0-9]+):[^d]?(docs\/)/\1:\2:\3/; s/[.,;:)]+$//')

# Source paths the docs and comments cite: a top-level folder of this repository and a file name
# with an extension (a pattern with * or {…} is not a path).
while IFS=: read -r file line path; do
  [ -e "$path" ] || report "$file:$line cites $path, which is not in the repository"
done < <(grep -noE '(^|[^A-Za-z0-9_./{}*-])(core|server|client|proto|tests|scripts|deploy)/[A-Za-z0-9_./-]+' "${files[@]}" |
  sed -E 's/^([^:]*):([0-9]+):[^a-z]?/\1:\2:/; s/[.,;:)]+$//' | grep -E '/[^/]+\.[a-z]+$')

# Sections: docs/<name>.md §N (also "docs/<name>.md, §N").
while IFS=: read -r file line doc section; do
  [ -f "$doc" ] || continue  # reported above
  grep -qE "^#+ ${section}[a-z]?[. ]" "$doc" ||
    report "$file:$line cites $doc §$section, which has no such section"
done < <(grep -noE 'docs/[a-z_]+\.md,? ?§ ?[0-9]+' "${files[@]}" |
  sed -E 's/^([^:]*):([0-9]+):(docs\/[a-z_]+\.md),? ?§ ?([0-9]+)$/\1:\2:\3:\4/')

exit $broken
