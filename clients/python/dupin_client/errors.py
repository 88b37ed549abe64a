"""The one exception the client raises: the server's {"error": {code, message, field}} plus status."""


class DupinError(Exception):
    """A server-side or transport error.

    code:    stable token from the server ("invalid_input", "too_large", "topology", "busy",
             "timeout", ...) or a client-side one ("connection", "bad_response", "invalid_option").
    message: human-readable text (the server's message names the offending element).
    field:   the offending element or option ("faces[12]", "params.hex_size") or None.
    status:  HTTP status (0 when no HTTP answer was received).
    """

    def __init__(self, code, message, field=None, status=0):
        super().__init__(message)
        self.code = code
        self.message = message
        self.field = field
        self.status = status

    def __str__(self):
        where = " (field {})".format(self.field) if self.field else ""
        status = "HTTP {} ".format(self.status) if self.status else ""
        return "{}{}: {}{}".format(status, self.code, self.message, where)

    def __repr__(self):
        return "DupinError(code={!r}, message={!r}, field={!r}, status={!r})".format(
            self.code, self.message, self.field, self.status)
