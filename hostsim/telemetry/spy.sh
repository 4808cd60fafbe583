#!/usr/bin/env bash
# spy.sh [SPY_ARGS...]: start lcm-spy with the hinfcontact types, so every channel shows decoded.
# Run through `make spy` (which builds the jar first), or directly with TELEM_JAR set.
#
# We call `java ... lcm.spy.HcSpy` ourselves instead of Debian's /usr/bin/lcm-spy, whose -Xincgc
# Java 17 rejects; JAVA_TOOL_OPTIONS=-XX:+IgnoreUnrecognizedVMOptions keeps any such option
# harmless anyway. The decoded-message view needs jchart2d (libjchart2d-java). The types jar is
# on both -cp and CLASSPATH: lcm-spy's type scan reads CLASSPATH and java.class.path.
# Environment: TELEM_JAR (the types jar), LCM_DEFAULT_URL (LCM's URL; default multicast),
# DISPLAY (an X server: a desktop, `ssh -X`, or Xvfb for headless checks), SPY_LOG (an LCM
# log to replay into the viewer once it is up: `make spy LOG=build/hil/paper_contact/run.lcm`),
# SPY_PROBE (a file the viewer's channel table is written to, every 0.2 s).
set -euo pipefail
here=$(dirname "$0")
jar=${TELEM_JAR:-build/lcm/hinfcontact_types.jar}
lcm_jar=/usr/share/java/lcm.jar
jchart=/usr/share/java/jchart2d.jar
for f in "$jar" "$lcm_jar" "$jchart"; do
  [[ -f $f ]] || { echo "spy: $f not found (make $jar; apt-get install liblcm-java libjchart2d-java)" >&2; exit 1; }
done
# Swing needs the full JRE (default-jre): default-jre-headless has no libawt_xawt.
java_home=$(dirname "$(dirname "$(readlink -f "$(command -v java)")")")
[[ -e $java_home/lib/libawt_xawt.so ]] ||
  { echo "spy: $java_home/lib/libawt_xawt.so missing: lcm-spy's window needs default-jre (not only -headless)" >&2; exit 1; }
[[ -n ${DISPLAY:-} ]] || { echo "spy: DISPLAY is not set: lcm-spy needs an X display (or Xvfb)" >&2; exit 1; }
url=${LCM_DEFAULT_URL:-udpm://239.255.76.67:7667?ttl=0}
if [[ $url == udpm://* ]]; then "$here/lcm-route.sh" ensure || exit 1; fi
export CLASSPATH="$jar${CLASSPATH:+:$CLASSPATH}"
export JAVA_TOOL_OPTIONS="${JAVA_TOOL_OPTIONS:+$JAVA_TOOL_OPTIONS }-XX:+IgnoreUnrecognizedVMOptions"
echo "spy: lcm-spy on $url with $jar" >&2
if [[ -n ${SPY_LOG:-} ]]; then
  [[ -f $SPY_LOG ]] || { echo "spy: $SPY_LOG not found" >&2; exit 1; }
  # Replay once the viewer has had time to start (Java start-up takes 2-5 s here).
  (sleep "${SPY_LOG_DELAY:-5}"; echo "spy: replaying $SPY_LOG" >&2
   lcm-logplayer --lcm-url="$url" "$SPY_LOG" >/dev/null) &
fi
# HcSpy (HcSpy.java, built beside the types jar): lcm-spy itself, with the race of its decoded
# views fixed; SPY_PROBE=FILE also writes its channel table to FILE (received, undecodable).
hcspy=$(dirname "$jar")/hcspy
[[ -f $hcspy/lcm/spy/HcSpy.class ]] || { echo "spy: $hcspy/lcm/spy/HcSpy.class not found (make spy builds it)" >&2; exit 1; }
exec java -server -Djava.net.preferIPv4Stack=true -Xmx256m -ea -cp "$lcm_jar:$jchart:$jar:$hcspy" \
  lcm.spy.HcSpy --lcm-url="$url" ${SPY_PROBE:+--counts "$SPY_PROBE"} "$@"
