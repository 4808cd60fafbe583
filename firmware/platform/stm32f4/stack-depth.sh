#!/usr/bin/env bash
# stack-depth.sh ROOT CI_FILE...: worst-case stack depth of ROOT's call tree from GCC's
# -fcallgraph-info=su files (.ci, VCG: a node per function with its frame size from
# -fstack-usage, an edge per call). Prints the depth, the deepest path, and what it could not
# count: callees without a .ci (library functions such as sinf from newlib, which have their own
# small frames) and indirect calls (function pointers, e.g. the port hooks). Exit 1 on recursion,
# a dynamic frame, or a ROOT not found.
set -euo pipefail
root=$1; shift
awk -v root="$root" '
  /^node:/ {
    t = $0; sub(/.*title: "/, "", t); sub(/".*/, "", t)
    l = $0; sub(/.*label: "/, "", l); sub(/".*/, "", l)
    if (l !~ / bytes /) next            # a declaration: the definition is in another .ci
    n = split(l, parts, /\\n/)
    bytes = parts[n]; split(bytes, b, " ")
    frame[t] = b[1] + 0
    if (bytes ~ /dynamic/ && bytes !~ /bounded/) dyn[t] = 1
    known[t] = 1
  }
  /^edge:/ {
    s = $0; sub(/.*sourcename: "/, "", s); sub(/".*/, "", s)
    d = $0; sub(/.*targetname: "/, "", d); sub(/".*/, "", d)
    key = s SUBSEP d
    if (!(key in seen)) { seen[key] = 1; nout[s]++; out[s, nout[s]] = d }
  }
  function depth(f,    i, c, best, dc) {
    if (f in memo) return memo[f]
    if (f in onstack) { recursion = recursion " " f; return 0 }
    if (!(f in known)) {
      if (f == "__indirect_call") indirect = 1; else unknown[f] = 1
      return 0
    }
    if (f in dyn) dynamic = dynamic " " f
    onstack[f] = 1
    best = 0; next_of[f] = ""
    for (i = 1; i <= nout[f]; i++) {
      c = out[f, i]; dc = depth(c)
      if (dc > best || next_of[f] == "") { if (dc >= best) { best = dc; next_of[f] = c } }
    }
    delete onstack[f]
    memo[f] = frame[f] + best
    return memo[f]
  }
  END {
    if (!(root in known)) { print "stack-depth: " root " not found in the .ci files"; exit 1 }
    total = depth(root)
    path = root; f = root
    path = root "(" frame[root] ")"
    while (next_of[f] != "" && (next_of[f] in known)) { f = next_of[f]; path = path " -> " f "(" frame[f] ")" }
    printf "stack depth of %s: %d bytes (static frames along the deepest path)\n", root, total
    printf "  path: %s\n", path
    u = ""; for (k in unknown) u = u " " k
    if (u != "") printf "  not counted (no .ci: library functions):%s\n", u
    if (indirect) print "  not counted: indirect calls (function pointers)"
    if (recursion != "") { print "  RECURSION:" recursion; exit 1 }
    if (dynamic != "") { print "  DYNAMIC frames:" dynamic; exit 1 }
  }' "$@"
