#!/bin/sh
# Stands in for eta_node: says it is ready, then never finishes. eta_team must stop it.
# Its arguments (eta_node's, including the log path) stay on its command line, so the test can
# tell whether it is still running.
echo "READY"
while :; do sleep 1; done
