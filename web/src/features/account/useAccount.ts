// The account state of the studio: open single-user mode, signed in, or
// signed out (with why). Any 401 a request gets turns it to signed out.
import { useCallback, useEffect, useState } from 'react';
import { api, ApiError, type Me } from '../../api/client';
import { describeError } from '../../shared/errors';

export type AccountState =
  | { kind: 'loading' }
  | { kind: 'open' }
  | { kind: 'signed-in'; me: Me }
  | { kind: 'signed-out'; notice?: string };

/** What `GET /auth/me` (or its failure) says about the account. */
export function accountFrom(result: { me: Me } | { error: unknown }): AccountState {
  if ('me' in result) return result.me.accounts && result.me.user ? { kind: 'signed-in', me: result.me } : { kind: 'open' };
  const e = result.error;
  return e instanceof ApiError && e.status === 401 ? { kind: 'signed-out' } : { kind: 'signed-out', notice: describeError(e) };
}

export function useAccount() {
  const [state, setState] = useState<AccountState>({ kind: 'loading' });
  const refresh = useCallback(() => {
    api.me().then(
      (me) => {
        setState(accountFrom({ me }));
      },
      (error: unknown) => {
        setState(accountFrom({ error }));
      },
    );
  }, []);
  useEffect(() => {
    refresh();
    api.onUnauthorized = () => {
      setState({ kind: 'signed-out', notice: 'Your session has ended: sign in again.' });
    };
    return () => {
      api.onUnauthorized = null;
    };
  }, [refresh]);
  return { state, refresh, setState };
}
