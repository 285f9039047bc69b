import { useCallback } from 'react';
import { api } from '../../api/client';
import { BundleImport } from './BundleImport';
import { ErrorMessage } from '../../shared/ErrorMessage';
import { LoadMore } from '../../shared/LoadMore';
import { ProjectForm } from './ProjectForm';
import { ProjectList } from './ProjectList';
import { usePaged } from '../../shared/hooks/usePaged';

export function ProjectsPage() {
  const fetchPage = useCallback((cursor: string | null) => api.listProjects({ cursor }), []);
  const { items, nextCursor, loading, error, loadMore, prepend } = usePaged(fetchPage);
  return (
    <div className="page">
      <h1>Projects</h1>
      <ErrorMessage error={error} context="Loading the projects" />
      {items === null ? loading ? <p className="muted">Loading…</p> : null : <ProjectList projects={items} />}
      <LoadMore nextCursor={nextCursor} loading={loading} onLoadMore={loadMore} />
      <ProjectForm onCreated={prepend} />
      <BundleImport />
    </div>
  );
}
