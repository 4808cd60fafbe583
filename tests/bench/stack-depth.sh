#!/usr/bin/env bash
# stack-depth.sh ROOT CI_FILE...: worst static stack depth (bytes) of ROOT's call tree from
# GCC's -fcallgraph-info=su files (one node per function with its -fstack-usage frame, one edge
# per call). Prints "DEPTH PATH"; library callees without a .ci (newlib's sinf, memcpy ...) count
# 0 and are listed after "uncounted:". Exit 1 on recursion, a dynamic frame or an unknown ROOT.
set -euo pipefail
root=$1; shift
awk -v root="$root" '
  /^node:/ {
    t = $0; sub(/.*title: "/, "", t); sub(/".*/, "", t)
    l = $0; sub(/.*label: "/, "", l); sub(/".*/, "", l)
    if (l !~ / bytes /) next
    n = split(l, parts, /\\n/); split(parts[n], b, " ")
    frame[t] = b[1] + 0; known[t] = 1
    if (parts[n] ~ /dynamic/ && parts[n] !~ /bounded/) dyn = dyn " " t
  }
  /^edge:/ {
    s = $0; sub(/.*sourcename: "/, "", s); sub(/".*/, "", s)
    d = $0; sub(/.*targetname: "/, "", d); sub(/".*/, "", d)
    if (!((s, d) in seen)) { seen[s, d] = 1; nout[s]++; out[s, nout[s]] = d }
  }
  function depth(f,    i, c, best, dc) {
    if (f in memo) return memo[f]
    if (f in onstack) { rec = rec " " f; return 0 }
    if (!(f in known)) { unk[f] = 1; return 0 }
    onstack[f] = 1; best = 0; nxt[f] = ""
    for (i = 1; i <= nout[f]; i++) { c = out[f, i]; dc = depth(c); if (dc > best) { best = dc; nxt[f] = c } }
    delete onstack[f]
    return memo[f] = frame[f] + best
  }
  END {
    if (!(root in known)) { print "stack-depth: " root " not in the .ci files" > "/dev/stderr"; exit 1 }
    total = depth(root); path = root "(" frame[root] ")"; f = root
    while (nxt[f] != "") { f = nxt[f]; path = path ">" f "(" frame[f] ")" }
    u = ""; for (k in unk) u = u " " k
    printf "%d %s uncounted:%s\n", total, path, (u == "" ? " none" : u)
    if (rec != "" || dyn != "") { print "stack-depth: recursion:" rec " dynamic:" dyn > "/dev/stderr"; exit 1 }
  }' "$@"
