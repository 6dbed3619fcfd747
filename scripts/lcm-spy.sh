#!/usr/bin/env bash
# lcm-spy with goalkeeper's message types on its classpath (Debian's lcm-spy script fixes
# its own classpath, so it cannot be pointed at another jar). Arguments go to lcm-spy,
# e.g. `bash scripts/lcm-spy.sh --lcm-url='udpm://239.255.76.67:7667?ttl=0'`.
# The jar is built with the project when a JDK and liblcm-java are installed.
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
jar=${GK_LCM_TYPES_JAR:-$(ls -t "$here"/build/*/java/goalkeeper-lcm.jar 2>/dev/null | head -1 || true)}
if [ -z "$jar" ] || [ ! -f "$jar" ]; then
  echo "lcm-spy.sh: no build/*/java/goalkeeper-lcm.jar: install a JDK (default-jdk) and liblcm-java, then build" >&2
  exit 1
fi
cp=/usr/share/java/lcm.jar:$jar
[ -f /usr/share/java/jchart2d.jar ] && cp=$cp:/usr/share/java/jchart2d.jar
exec java -Djava.net.preferIPv4Stack=true -Xmx128m -cp "$cp" lcm.spy.Spy "$@"
