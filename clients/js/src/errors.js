// DupinError: the server's {"error": {code, message, field}} plus the HTTP status (0 = no answer).
export class DupinError extends Error {
  constructor(code, message, field = null, status = 0) {
    super(message);
    this.name = 'DupinError';
    this.code = code;
    this.field = field ?? null;
    this.status = status;
  }

  toString() {
    const where = this.field ? ` (field ${this.field})` : '';
    const status = this.status ? `HTTP ${this.status} ` : '';
    return `${status}${this.code}: ${this.message}${where}`;
  }
}
