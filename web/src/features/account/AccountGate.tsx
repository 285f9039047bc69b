// Who is using the studio. Without accounts (a loopback studio with no users)
// the teacher types a name that goes with every change, as before. With
// accounts the studio asks to sign in, shows the user's name and a way out,
// and comes back here whenever a request answers 401.
import { useState, type ReactNode, type SubmitEvent } from 'react';
import { api } from '../../api/client';
import { TeacherName } from '../../shared/TeacherName';
import { describeError } from '../../shared/errors';
import { useAccount } from './useAccount';
import './account.css';

function LoginForm({ onDone, notice }: { onDone: () => void; notice?: string }) {
  const [username, setUsername] = useState('');
  const [password, setPassword] = useState('');
  const [error, setError] = useState<string | null>(null);
  const [busy, setBusy] = useState(false);
  const submit = async (e: SubmitEvent<HTMLFormElement>) => {
    e.preventDefault();
    setBusy(true);
    setError(null);
    try {
      await api.login(username.trim(), password);
      setPassword('');
      onDone();
    } catch (err) {
      setError(describeError(err));
    } finally {
      setBusy(false);
    }
  };
  return (
    <form className="login card" onSubmit={(e) => void submit(e)} data-testid="login-form" aria-label="Sign in">
      <h1>Sign in to taskstudio</h1>
      {notice && <p className="muted">{notice}</p>}
      <label htmlFor="login-user">User name</label>
      <input id="login-user" autoComplete="username" value={username} autoFocus onChange={(e) => {
          setUsername(e.target.value);
        }} />
      <label htmlFor="login-password">Password</label>
      <input id="login-password" type="password" autoComplete="current-password" value={password} onChange={(e) => {
          setPassword(e.target.value);
        }} />
      {error && (
        <p className="error" role="alert" data-testid="login-error">
          {error}
        </p>
      )}
      <button type="submit" disabled={busy || !username.trim() || !password}>
        {busy ? 'Signing in…' : 'Sign in'}
      </button>
    </form>
  );
}

/** The header's account part and the gate in front of the pages. */
export function AccountGate({ header, children }: { header: (account: ReactNode) => ReactNode; children: ReactNode }) {
  const { state, refresh, setState } = useAccount();
  if (state.kind === 'loading') return <>{header(null)}</>;
  if (state.kind === 'signed-out') {
    return (
      <>
        {header(null)}
        <main>
          <LoginForm onDone={refresh} notice={state.notice} />
        </main>
      </>
    );
  }
  const account =
    state.kind === 'open' ? (
      <TeacherName />
    ) : (
      <span className="account" data-testid="account">
        Signed in as <strong data-testid="account-name">{state.me.user?.username}</strong>
        {state.me.user?.is_admin ? ' (admin)' : ''}{' '}
        <button
          type="button"
          className="link"
          data-testid="sign-out"
          onClick={() => {
            void api.logout().finally(() => {
              setState({ kind: 'signed-out' });
            });
          }}
        >
          Sign out
        </button>
      </span>
    );
  return (
    <>
      {header(account)}
      <main>{children}</main>
    </>
  );
}
