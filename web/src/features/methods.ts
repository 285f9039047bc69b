// The studio's methods, in the order their panels appear on a demonstration
// page. A new method is one folder under `features/` and one line here.
import { aogMethod } from './aog/method';
import type { Method } from './method';
import { scfgMethod } from './scfg/method';
import { rnnMethod } from './rnn/method';
import { taogMethod } from './taog/method';

export const methods: readonly Method[] = [scfgMethod, aogMethod, taogMethod, rnnMethod];
