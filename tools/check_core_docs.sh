#!/bin/sh
# Fails when a public core header lacks its documentation (project rule: Doxygen-style comments on public
# core headers): every core/*/*.h must open with a file comment (the first non-blank line after `#pragma once`),
# and every namespace-scope class/struct/enum definition and free function declaration must be directly preceded
# by a comment line (`//`, `///`, `/* */`; `template <...>` and `[[attribute]]` lines may sit in between).
# Member functions and data members are not checked (their names often say enough).
#
# Usage: tools/check_core_docs.sh [HEADER...]
#   No argument: checks core/*/*.h of the repository this script belongs to, minus EXCLUDE.
#   With arguments: checks exactly those files (EXCLUDE does not apply).
#   --self-test: checks the checker on built-in headers with known problems.
# Prints one `file:line: message` per problem and exits 1 if there is any, 0 otherwise.
# POSIX sh + awk only (no python: CI machines may not have it).
set -eu

# Headers exempt from the check (paths relative to the repository root; a folder excludes the headers under
# it). Empty: every public core header is documented.
EXCLUDE=""

root=$(cd "$(dirname "$0")/.." && pwd)
self=$(cd "$(dirname "$0")" && pwd)/$(basename "$0")

# --self-test: runs the checker on small headers with known problems (so the lint test cannot pass vacuously).
if [ "${1:-}" = "--self-test" ]; then
  tmp=$(mktemp -d)
  trap 'rm -rf "$tmp"' EXIT
  cat >"$tmp/bad.h" <<'HDR'
#pragma once
// File comment.
#include <vector>

namespace lmsckf::demo {

class Forward;
struct Undocumented {
  int x = 0;
};
/// Documented.
template <typename T>
class Documented {
 public:
  void member();
};
inline constexpr int kVariable = 3;
int undocumentedFunction(int a,
                         int b);
/// Documented "string { with braces".
inline int documented() { return '{'; }

template <typename T>
void Documented<T>::member() {}
enum class Mode { kA, kB };

namespace detail {
std::vector<int> nested();
}  // namespace detail
}  // namespace lmsckf::demo
HDR
  printf '#pragma once
#include <vector>
// too late
namespace a {
/// ok
struct S {};
}
' >"$tmp/nofile.h"
  expected="$tmp/nofile.h:1: no file comment after #pragma once (say what the file is for)
$tmp/bad.h:8: type definition without a preceding comment
$tmp/bad.h:18: function undocumentedFunction() without a preceding comment
$tmp/bad.h:25: type definition without a preceding comment
$tmp/bad.h:28: function nested() without a preceding comment"
  got=$(sh "$self" "$tmp/nofile.h" "$tmp/bad.h" | grep -v '^check_core_docs:') && rc=0 || rc=$?
  if [ "$got" != "$expected" ]; then
    printf 'check_core_docs self-test FAILED\n--- expected\n%s\n--- got\n%s\n' "$expected" "$got" >&2
    exit 1
  fi
  sh "$self" "$tmp/bad.h" >/dev/null && { echo "check_core_docs self-test FAILED: exit status 0 on bad input" >&2; exit 1; }
  echo "check_core_docs self-test ok"
  exit 0
fi

excluded() {
  for e in $EXCLUDE; do
    case "$1" in
      "$e" | "$e"/*) return 0 ;;
    esac
  done
  return 1
}

if [ $# -eq 0 ]; then
  cd "$root"
  set --
  for f in core/*/*.h; do
    [ -f "$f" ] || continue
    excluded "$f" || set -- "$@" "$f"
  done
  [ $# -gt 0 ] || { echo "check_core_docs: no headers under $root/core" >&2; exit 1; }
fi
for f in "$@"; do
  [ -f "$f" ] && [ -r "$f" ] || { echo "check_core_docs: $f: no such readable file" >&2; exit 2; }
done

awk '
function report(line, msg) { printf "%s:%d: %s\n", FILENAME, line, msg; bad++ }
function report_in(file, line, msg) { printf "%s:%d: %s\n", file, line, msg; bad++ }

# Removes comments, string and character literals so that braces and keywords are counted in code only.
function strip(s,    out, i, c, n) {
  out = ""; n = length(s)
  for (i = 1; i <= n; i++) {
    c = substr(s, i, 1)
    if (in_block) {
      if (c == "*" && substr(s, i + 1, 1) == "/") { in_block = 0; i++ }
      continue
    }
    if (c == "/" && substr(s, i + 1, 1) == "/") break
    if (c == "/" && substr(s, i + 1, 1) == "*") { in_block = 1; i++; continue }
    if (c == "\"" || c == "\047") {
      q = c
      for (i++; i <= n; i++) {
        c = substr(s, i, 1)
        if (c == "\\") { i++; continue }
        if (c == q) break
      }
      out = out "\"\""
      continue
    }
    out = out c
  }
  return out
}

# Classifies the statement that starts at namespace scope (text so far in `stmt`, first line `stmt_line`).
# Returns 1 once it is decided.
function classify(    t, head) {
  t = stmt
  sub(/^[ \t]+/, "", t)
  if (t ~ /^(using|typedef|static_assert|extern[ \t]+template|friend)[ \t(]/ || t ~ /^namespace([ \t{]|$)/) return 1
  if (t ~ /^(inline[ \t]+)?(class|struct|union|enum)([ \t{]|$)/) {
    if (t !~ /[{;]/) return 0           # the head goes on; wait for { or ;
    if (t ~ /\{/ && !stmt_doc) report(stmt_line, "type definition without a preceding comment")
    return 1                             # "class X;" is a forward declaration: nothing to document
  }
  if (t ~ /[=;{]/ || t ~ /\(/) {
    head = t
    if (index(head, "(") == 0) return 1  # a variable
    eq = index(head, "="); par = index(head, "(")
    if (eq > 0 && eq < par && substr(head, eq - 1, 2) !~ /(<=|>=|==|!=)/ && head !~ /operator[^(]*=/) return 1
    name = substr(head, 1, par - 1)
    sub(/[ \t]+$/, "", name)
    if (name ~ /operator/) name = substr(name, index(name, "operator"))
    else { sub(/^.*[ \t*&]/, "", name) }
    if (name ~ /::/) return 1            # out-of-class member definition (documented at its declaration)
    if (name ~ /^[A-Z][A-Z0-9_]*$/) return 1  # a macro invocation
    if (!stmt_doc) report(stmt_line, "function " name "() without a preceding comment")
    return 1
  }
  return 0
}

FNR == 1 {
  if (NR > 1) finish_file()
  cur = FILENAME
  files++; in_block = 0; depth = 0; nsdepth = 0; after_pragma = 0; file_comment = -1
  prev_doc = 0; stmt = ""; stmt_open = 0; stmt_doc = 0
  for (k in kind) delete kind[k]
}

function finish_file() {
  if (file_comment != 1) report_in(cur, 1, "no file comment after #pragma once (say what the file is for)")
}

{
  raw = $0
  trimmed = raw; sub(/^[ \t]+/, "", trimmed); sub(/[ \t]+$/, "", trimmed)
  code = strip(raw)
  ctrim = code; sub(/^[ \t]+/, "", ctrim); sub(/[ \t]+$/, "", ctrim)
  is_comment = (ctrim == "" && trimmed != "")

  # File comment: the first non-blank line after #pragma once.
  if (file_comment == -1) {
    if (trimmed ~ /^#[ \t]*pragma[ \t]+once/) { after_pragma = 1; next }
    if (after_pragma && trimmed != "") file_comment = (is_comment ? 1 : 0)
  }

  if (trimmed == "") { prev_doc = 0; next }
  if (is_comment) { prev_doc = 1; next }
  if (ctrim ~ /^#/) { prev_doc = 0; next }

  at_ns_scope = (depth == nsdepth)
  if (at_ns_scope && !stmt_open) {
    if (ctrim ~ /^template[ \t]*</ || ctrim ~ /^\[\[.*\]\]$/) next   # keeps prev_doc for the declaration
    stmt = ctrim; stmt_open = 1; stmt_doc = prev_doc; stmt_line = FNR
    if (classify()) stmt_open = 2
  } else if (at_ns_scope && stmt_open == 1) {
    stmt = stmt " " ctrim
    if (classify()) stmt_open = 2
  }
  prev_doc = 0

  # Braces: a namespace brace keeps namespace scope, any other opens a nested scope.
  n = length(code)
  for (i = 1; i <= n; i++) {
    c = substr(code, i, 1)
    if (c == "{") {
      depth++
      pre = substr(code, 1, i - 1)
      isns = (depth - 1 == nsdepth) && (pre ~ /(^|[ \t])namespace([ \t][A-Za-z0-9_:]*)?[ \t]*$/ || pre ~ /extern[ \t]+""[ \t]*$/)
      kind[depth] = isns
      if (isns) { nsdepth = depth; stmt_open = 0 }
      code = substr(code, 1, i - 1) " " substr(code, i + 1)   # so that the next match searches after it
    } else if (c == "}") {
      if (depth > 0 && kind[depth]) nsdepth = depth - 1
      depth--
      if (depth == nsdepth) stmt_open = 0
    } else if (c == ";" && depth == nsdepth) {
      stmt_open = 0
    }
  }
  if (stmt_open == 2 && depth == nsdepth && ctrim ~ /[;}]$/) stmt_open = 0
}

END {
  if (NR > 0) finish_file()
  if (bad) { printf "check_core_docs: %d problem(s); the rules are at the top of tools/check_core_docs.sh\n", bad; exit 1 }
  printf "core docs ok: %d header(s)\n", files
}
' "$@"
