// The projects, searchable by name; a new project; a bundle or dataset import.
import { useCallback, useState } from 'react';
import { api } from '../../api/client';
import { BundleImport } from './BundleImport';
import { ErrorMessage } from '../../shared/ErrorMessage';
import { LoadMore } from '../../shared/LoadMore';
import { ProjectForm } from './ProjectForm';
import { ProjectList } from './ProjectList';
import { Tour } from './Tour';
import { usePaged } from '../../shared/hooks/usePaged';
import { SearchBox } from '../../shared/SearchBox';

export function ProjectsPage() {
  const [q, setQ] = useState('');
  const fetchPage = useCallback((cursor: string | null) => api.listProjects({ cursor, q }), [q]);
  const { items, nextCursor, loading, error, loadMore, prepend } = usePaged(fetchPage);
  return (
    <div className="page">
      <h1>Projects</h1>
      {items && !q ? <Tour projects={items} /> : null}
      <SearchBox label="Search" placeholder="a project's name" onSearch={setQ} testId="project-search" />
      <ErrorMessage error={error} context="Loading the projects" />
      {items === null ? (
        loading ? (
          <p className="muted">Loading…</p>
        ) : null
      ) : items.length === 0 && q ? (
        <p className="muted" data-testid="project-none">
          No project’s name contains “{q}”.
        </p>
      ) : (
        <ProjectList projects={items} />
      )}
      <LoadMore nextCursor={nextCursor} loading={loading} onLoadMore={loadMore} />
      <ProjectForm onCreated={prepend} />
      <BundleImport />
    </div>
  );
}
