// dupin-client: ES module for the dupin PHex remeshing service (Node >= 20 and browsers).
export { Client, MEDIA_TYPES, STREAM_TYPE, readProgressStream, retryAfterSeconds, wireParams } from './client.js';
export { DupinError } from './errors.js';
export { Result, featureCurves } from './result.js';
export { parseObj, objText } from './obj.js';
export { triangulateFace } from './triangulate.js';
