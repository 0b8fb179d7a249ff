// Checks a Foxglove message twice: against the JSON Schema its channel advertises (what
// Drift claims) and against the published Foxglove schema of that name (@foxglove/schemas,
// what Foxglove and Lichtblick expect), with Ajv.
import Ajv2020 from 'ajv/dist/2020.js';
import published from '@foxglove/schemas/jsonschema.js';

const ajv = new Ajv2020({ strict: false, allErrors: true });
const compiled = new Map();

function validatorFor(key, schemaText) {
  if (!compiled.has(key)) compiled.set(key, ajv.compile(typeof schemaText === 'string' ? JSON.parse(schemaText) : schemaText));
  return compiled.get(key);
}

// Throws naming the topic and the first problems; returns the decoded message.
export function checkMessage(topic, schemaName, schemaText, bytes) {
  const text = new TextDecoder('utf-8', { fatal: true }).decode(bytes);
  const message = JSON.parse(text);
  const own = validatorFor('advertised:' + schemaName + ':' + schemaText.length, schemaText);
  if (!own(message)) throw new Error(`${topic}: not valid against its advertised ${schemaName}: ${ajv.errorsText(own.errors)}`);
  if (schemaName.startsWith('foxglove.')) {
    const ref = published[schemaName.slice('foxglove.'.length)];
    if (!ref) throw new Error(`${topic}: ${schemaName} is not a published Foxglove schema`);
    const theirs = validatorFor('published:' + schemaName, ref);
    if (!theirs(message)) throw new Error(`${topic}: not valid against the published ${schemaName}: ${ajv.errorsText(theirs.errors)}`);
  }
  return message;
}

export function yawOf(q) {
  return Math.atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z));
}

export function angleDiff(a, b) {
  return Math.abs(Math.atan2(Math.sin(a - b), Math.cos(a - b)));
}
