import { a } from './a.js';
import { leaf } from './leaf.js';
export const b = () => a() + leaf;
