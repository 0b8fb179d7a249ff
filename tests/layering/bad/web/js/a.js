// Breaks: a.js and b.js import each other.
import { b } from './b.js';
export const a = () => b;
