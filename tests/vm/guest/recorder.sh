# Sourced by the guest jobs: real candump -L vcan0 recording into a file, started and stopped
# by a readiness handshake instead of fixed sleeps. A marker frame that no node of the bus uses
# is sent until the log shows it: on start, candump is then bound and recording; on stop, every
# frame sent before the marker is in the log (one socket delivers in order and candump -L
# flushes each line). The markers are then removed, so the log holds only the run's frames.
#   recorder_start LOG     recorder_stop LOG     (one recording at a time; 0 = ok, 1 = failed)
readonly recorder_marker_id=7FE  # not in the message catalogue, nor in the smoke job's frames
readonly recorder_tries=200 recorder_poll_s=0.05  # up to 10 s for candump to answer

recorder_pid=""

# Sends marker payload $2 until LOG $1 shows it.
recorder_handshake() {
  tries=0
  while [ $tries -lt $recorder_tries ]; do
    cansend vcan0 "$recorder_marker_id#$2" || return 1
    sleep $recorder_poll_s
    grep -q " vcan0 $recorder_marker_id#$2\$" "$1" && return 0
    tries=$((tries + 1))
  done
  echo "recorder: candump did not record the marker $recorder_marker_id#$2 within 10 s" >&2
  return 1
}

recorder_start() {
  candump -L vcan0 >"$1" 2>"$1.err" &
  recorder_pid=$!
  recorder_handshake "$1" 5354 # "ST"
}

recorder_stop() {
  recorder_handshake "$1" 454E # "EN"
  status=$?
  kill -INT "$recorder_pid"
  wait "$recorder_pid"
  grep -v " vcan0 $recorder_marker_id#" "$1" >"$1.run"
  mv "$1.run" "$1"
  return $status
}
