// A project's members and their roles (only with accounts on). Owners and
// administrators add members, change roles and remove them; others see the list.
import { useEffect, useState, type SubmitEvent } from 'react';
import { api, type Me, type Member, type Role } from '../../api/client';
import { describeError } from '../../shared/errors';

const ROLES: Role[] = ['viewer', 'reviewer', 'teacher', 'owner'];
const HINT: Record<Role, string> = {
  viewer: 'reads everything',
  reviewer: 'also labels and answers dialogues',
  teacher: 'also edits demonstrations and runs jobs',
  owner: 'also manages members and deletes the project',
};

export function MembersPanel({ projectId }: { projectId: string }) {
  const [me, setMe] = useState<Me | null>(null);
  const [members, setMembers] = useState<Member[]>([]);
  const [error, setError] = useState<string | null>(null);
  const [username, setUsername] = useState('');
  const [role, setRole] = useState<Role>('viewer');

  useEffect(() => {
    let live = true;
    api
      .me()
      .then(async (m) => {
        if (!live) return;
        setMe(m);
        if (m.accounts) setMembers((await api.listMembers(projectId)).items);
      })
      .catch((e: unknown) => {
        if (live) setError(describeError(e));
      });
    return () => {
      live = false;
    };
  }, [projectId]);

  if (!me?.accounts) return null;
  const mine = members.find((m) => m.username === me.user?.username)?.role;
  const manages = Boolean(me.user?.is_admin) || mine === 'owner';
  const change = async (work: () => Promise<{ items: Member[] }>) => {
    setError(null);
    try {
      setMembers((await work()).items);
    } catch (e) {
      setError(describeError(e));
    }
  };
  const add = (e: SubmitEvent<HTMLFormElement>) => {
    e.preventDefault();
    const name = username.trim();
    if (!name) return;
    void change(() => api.putMember(projectId, name, role)).then(() => {
      setUsername('');
    });
  };
  return (
    <section className="card members" data-testid="members-panel" aria-label="Members">
      <h2>Members</h2>
      <ul>
        {members.map((m) => (
          <li key={m.username} data-testid="member">
            <strong>{m.username}</strong>{' '}
            {manages ? (
              <select
                aria-label={`role of ${m.username}`}
                value={m.role}
                onChange={(e) => {
                  void change(() => api.putMember(projectId, m.username, e.target.value as Role));
                }}
              >
                {ROLES.map((r) => (
                  <option key={r} value={r}>
                    {r}
                  </option>
                ))}
              </select>
            ) : (
              <span className="muted">{m.role}</span>
            )}{' '}
            {manages && m.username !== me.user?.username && (
              <button
                type="button"
                className="link"
                onClick={() => {
                  void change(() => api.deleteMember(projectId, m.username));
                }}
              >
                remove
              </button>
            )}
          </li>
        ))}
      </ul>
      {manages && (
        <form onSubmit={add} className="member-add">
          <label htmlFor="member-name">Add</label>
          <input
            id="member-name"
            placeholder="user name"
            value={username}
            onChange={(e) => {
              setUsername(e.target.value);
            }}
            data-testid="member-name"
          />
          <select aria-label="role" value={role} onChange={(e) => {
              setRole(e.target.value as Role);
            }}
            data-testid="member-role"
          >
            {ROLES.map((r) => (
              <option key={r} value={r}>
                {r} — {HINT[r]}
              </option>
            ))}
          </select>
          <button type="submit">Add member</button>
        </form>
      )}
      {error && (
        <p className="error" role="alert">
          {error}
        </p>
      )}
    </section>
  );
}
