import { describe, expect, it } from 'vitest';
import { ApiError } from '../../api/client';
import { accountFrom } from './useAccount';

describe('the account state', () => {
  it('is open without accounts, signed in with a user, signed out on 401', () => {
    expect(accountFrom({ me: { accounts: false, user: null } })).toEqual({ kind: 'open' });
    const user = { id: 'u1', username: 'vic', is_admin: false, created_at: '2026-12-20T00:00:00Z' };
    expect(accountFrom({ me: { accounts: true, user } })).toEqual({ kind: 'signed-in', me: { accounts: true, user } });
    expect(accountFrom({ error: new ApiError(401, null, 'sign in first') })).toEqual({ kind: 'signed-out' });
    const down = accountFrom({ error: new ApiError(0, null, 'network error: refused') });
    expect(down).toEqual({ kind: 'signed-out', notice: 'network error: refused' });
  });
});
