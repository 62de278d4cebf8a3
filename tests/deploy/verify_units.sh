#!/usr/bin/env bash
# systemd-analyze verify on the shipped units, their ExecStart pointed at the build's programs (the installed
# paths do not exist here) and the template given an instance. Any line it prints is a mistake (an unknown
# key, a bad value, a missing program); the unit files are otherwise checked as systemd reads them.
set -euo pipefail
units_dir="$1" bin_dir="$2" work_dir="$3"
rm -rf "$work_dir" && mkdir -p "$work_dir"
for unit in "$units_dir"/*.service; do
  name="$(basename "$unit")"
  name="${name/@.service/@boat-1.service}"
  sed "s|/usr/local/bin/|$bin_dir/|g" "$unit" > "$work_dir/$name"
done
output="$(systemd-analyze verify "$work_dir"/*.service 2>&1)" || { echo "$output"; exit 1; }
if [[ -n "$output" ]]; then echo "$output"; exit 1; fi
echo "verified: $(cd "$work_dir" && echo *.service)"
