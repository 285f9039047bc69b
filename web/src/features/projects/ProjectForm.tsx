import { useState, type SubmitEvent } from 'react';
import { api, type Project } from '../../api/client';
import { ErrorMessage } from '../../shared/ErrorMessage';

export function ProjectForm({ onCreated }: { onCreated: (p: Project) => void }) {
  const [name, setName] = useState('');
  const [description, setDescription] = useState('');
  const [busy, setBusy] = useState(false);
  const [error, setError] = useState<unknown>(null);

  const submit = (e: SubmitEvent<HTMLFormElement>) => {
    e.preventDefault();
    setBusy(true);
    setError(null);
    api.createProject({ name: name.trim(), description: description.trim() }).then(
      (p) => {
        setBusy(false);
        setName('');
        setDescription('');
        onCreated(p);
      },
      (err: unknown) => {
        setBusy(false);
        setError(err);
      },
    );
  };

  return (
    <form className="card form" onSubmit={submit} aria-labelledby="new-project-heading" data-testid="project-form">
      <h2 id="new-project-heading">New project</h2>
      <label htmlFor="project-name">Name</label>
      <input id="project-name" required value={name} onChange={(e) => { setName(e.target.value); }} />
      <label htmlFor="project-description">Description</label>
      <textarea id="project-description" rows={2} value={description} onChange={(e) => { setDescription(e.target.value); }} />
      <div className="actions">
        <button type="submit" disabled={busy || name.trim() === ''}>
          Create project
        </button>
      </div>
      <ErrorMessage error={error} context="Creating the project" />
    </form>
  );
}
