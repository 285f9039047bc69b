// Who is editing: the name goes with every change as X-Actor, so the history
// says who did what and undo/redo walk this teacher's own edits. Kept in
// this browser (localStorage). A change made without a name is saved as
// "anonymous", and the header says so (once per visit, until a name is typed
// or the teacher chooses to stay anonymous).
import { useEffect, useId, useState } from 'react';
import { api } from '../api/client';

const KEY = 'taskstudio.teacher';

function stored(): string {
  try {
    return localStorage.getItem(KEY) ?? '';
  } catch {
    return '';
  }
}

// Set at load, before any page sends a request.
api.actor = stored() || null;

const ANONYMOUS_KEY = 'taskstudio.anonymousOk';

function anonymousChosen(): boolean {
  try {
    return sessionStorage.getItem(ANONYMOUS_KEY) === 'yes';
  } catch {
    return false;
  }
}

export function TeacherName() {
  const id = useId();
  const [name, setName] = useState(stored);
  const [nudge, setNudge] = useState(false);
  useEffect(() => {
    api.onAnonymousEdit = () => {
      if (!anonymousChosen()) setNudge(true);
    };
    return () => {
      api.onAnonymousEdit = null;
    };
  }, []);
  const stayAnonymous = () => {
    setNudge(false);
    try {
      sessionStorage.setItem(ANONYMOUS_KEY, 'yes');
    } catch {
      // Private mode: asked again on the next edit.
    }
  };
  return (
    <span className="teacher-name">
      {nudge ? (
        <span className="anonymous-note" role="status" data-testid="anonymous-note">
          Saved as “anonymous”: type your name so the history says who did it{' '}
          <button type="button" className="link" data-testid="stay-anonymous" onClick={stayAnonymous}>
            stay anonymous
          </button>{' '}
        </span>
      ) : null}
      <label htmlFor={id}>Teacher</label>{' '}
      <input
        id={id}
        value={name}
        placeholder="your name"
        maxLength={200}
        className={nudge ? 'attention' : undefined}
        data-testid="teacher-name"
        onChange={(e) => {
          const v = e.target.value;
          setName(v);
          api.actor = v.trim() || null;
          if (v.trim()) setNudge(false);
          try {
            localStorage.setItem(KEY, v.trim());
          } catch {
            // Private mode: the name lasts for this page only.
          }
        }}
      />
    </span>
  );
}
