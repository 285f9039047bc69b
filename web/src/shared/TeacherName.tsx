// Who is editing: the name goes with every change as X-Actor, so the history
// says who did what and undo/redo walk this teacher's own edits. Kept in
// this browser (localStorage).
import { useId, useState } from 'react';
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

export function TeacherName() {
  const id = useId();
  const [name, setName] = useState(stored);
  return (
    <span className="teacher-name">
      <label htmlFor={id}>Teacher</label>{' '}
      <input
        id={id}
        value={name}
        placeholder="your name"
        maxLength={200}
        data-testid="teacher-name"
        onChange={(e) => {
          const v = e.target.value;
          setName(v);
          api.actor = v.trim() || null;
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
