# Sourced by the remesh scripts: dupin_post BODY_FILE CONTENT_TYPE ACCEPT URL OUT_FILE
# POSTs the file and leaves the answer's body in OUT_FILE; returns 0 on HTTP 2xx. Retries only
# what is safe to send again: 503 (busy, after its Retry-After) and a refused connection (a
# restarting server). A 504 is not retried: the server already spent the whole deadline on it.
# Any other error: the body goes to stderr and the function returns 22 (curl's --fail code).
DUPIN_RETRIES="${DUPIN_RETRIES:-4}"
dupin_post() {
  local body="$1" ctype="$2" accept="$3" url="$4" out="$5" headers code rc attempt wait ra
  headers="$(mktemp)"
  for attempt in $(seq 0 "$DUPIN_RETRIES"); do
    rc=0
    code="$(curl -sS -o "$out" -D "$headers" -w '%{http_code}' -H "Content-Type: $ctype" -H "Accept: $accept" \
      --data-binary @"$body" "$url")" || rc=$?
    wait=$((2 ** attempt))
    if [ "$rc" -eq 7 ]; then
      echo "dupin: cannot connect to $url (attempt $((attempt + 1)) of $((DUPIN_RETRIES + 1)))" >&2
    elif [ "$rc" -ne 0 ]; then
      rm -f "$headers"; return "$rc"
    elif [ "$code" = 503 ]; then
      ra="$(tr -d '\r' <"$headers" | awk -F': *' 'tolower($1) == "retry-after" { print $2 }' | tail -1)"
      case "$ra" in '' | *[!0-9]*) ;; *) wait="$ra" ;; esac
      echo "dupin: server busy (503), retrying in ${wait} s" >&2
    else
      break
    fi
    [ "$attempt" -lt "$DUPIN_RETRIES" ] && sleep "$wait"
  done
  rm -f "$headers"
  [ "$rc" -eq 7 ] && return 7
  case "$code" in
    2??) return 0 ;;
    *) cat "$out" >&2; echo >&2; return 22 ;;
  esac
}
