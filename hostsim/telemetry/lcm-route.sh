#!/usr/bin/env bash
# lcm-route.sh [check|ensure]: LCM's UDP multicast (udpm://239.255.76.67:7667?ttl=0) needs the
# loopback to carry multicast: lo up, MULTICAST flag, and a route for 224.0.0.0/4 on lo.
#   check   exit 0 if that holds, else print exactly what is missing and exit 1
#   ensure  as root, set whatever is missing (in the current network namespace); as non-root,
#           like check, printing the commands to run as root
# Inside a fresh network namespace (unshare -n) everything is missing; ensure sets it.
set -uo pipefail
mode=${1:-check}
group=239.255.76.67
missing=()
link=$(ip -o link show lo 2>/dev/null) || { echo "lcm-route: no loopback interface?" >&2; exit 1; }
[[ $link == *"UP"* && $link == *"LOWER_UP"* ]] || missing+=("ip link set lo up")
[[ $link == *"MULTICAST"* ]] || missing+=("ip link set lo multicast on")
route=$(ip route show 224.0.0.0/4 dev lo 2>/dev/null)
[[ -n $route ]] || missing+=("ip route add 224.0.0.0/4 dev lo")
if ((${#missing[@]} == 0)); then
  exit 0
fi
if [[ $mode == ensure && $(id -u) -eq 0 ]]; then
  for c in "${missing[@]}"; do
    # shellcheck disable=SC2086
    $c || { echo "lcm-route: '$c' failed" >&2; exit 1; }
  done
  r=$(ip route get $group 2>&1)
  [[ $r == *"dev lo"* ]] || { echo "lcm-route: multicast to $group still not on lo: $r" >&2; exit 1; }
  echo "lcm-route: set ${missing[*]}" >&2
  exit 0
fi
echo "lcm-route: LCM multicast on the loopback is not set up; missing (run as root):" >&2
for c in "${missing[@]}"; do echo "  sudo $c" >&2; done
exit 1
