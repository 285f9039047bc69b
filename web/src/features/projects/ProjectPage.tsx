import { Fragment, useCallback, useState } from 'react';
import { Link } from 'react-router-dom';
import { MembersPanel } from '../account/MembersPanel';
import { api, type Project } from '../../api/client';
import { DemonstrationList } from './DemonstrationList';
import { ErrorMessage } from '../../shared/ErrorMessage';
import { useLoaded } from '../../shared/hooks/useLoaded';
import { ExportMenu } from '../../shared/ExportMenu';
import { FrameGrammarEditor } from '../frames/FrameGrammarEditor';
import { LoadMore } from '../../shared/LoadMore';
import { UploadForm } from './UploadForm';
import { usePaged } from '../../shared/hooks/usePaged';
import { SearchBox } from '../../shared/SearchBox';
import { methodAppliesToProject } from '../method';
import { methods } from '../methods';
import './projects.css';

export function ProjectPage({ projectId }: { projectId: string }) {
  const { data: project, error: projectError } = useLoaded<Project>(() => api.getProject(projectId), [projectId]);

  const [q, setQ] = useState('');
  const [teacher, setTeacher] = useState('');
  const fetchPage = useCallback(
    (cursor: string | null) => api.listDemonstrations(projectId, { cursor, q, teacher: teacher || undefined }),
    [projectId, q, teacher],
  );
  const { items, nextCursor, loading, error, loadMore, prepend } = usePaged(fetchPage);
  // The methods' pages are linked where the project holds what they work on.
  // (From the models and the first 200 demonstrations, whatever the list's search.)
  const { data: models } = useLoaded(() => api.listAllModels(projectId), [projectId]);
  const { data: held } = useLoaded(() => api.listDemonstrations(projectId, { limit: 200 }), [projectId]);

  return (
    <div className="page">
      <nav className="breadcrumbs" aria-label="Breadcrumbs">
        <Link to="/">Projects</Link> › <span>{project?.name ?? projectId}</span>
      </nav>
      <h1 data-testid="project-title">{project?.name ?? 'Project'}</h1>
      {project?.description ? <p className="description">{project.description}</p> : null}
      <p className="project-links">
        <Link to={`/projects/${encodeURIComponent(projectId)}/models`} data-testid="models-link">
          Models
        </Link>
        {methods
          .filter((m) => methodAppliesToProject(m, { demonstrations: held?.items ?? [], models: models ?? [] }))
          .flatMap((m) => m.projectPages)
          .map((p) => (
            <Fragment key={p.path}>
              {' · '}
              <Link to={`/projects/${encodeURIComponent(projectId)}/${p.path}`} data-testid={p.testId}>
                {p.label}
              </Link>
            </Fragment>
          ))}
      </p>
      <ErrorMessage error={projectError} context="Loading the project" />
      <section aria-labelledby="demonstrations-heading">
        <h2 id="demonstrations-heading">Demonstrations</h2>
        <div className="list-filters">
          <SearchBox label="Search" placeholder="a demonstration's name" onSearch={setQ} testId="demonstration-search" />
          <SearchBox label="Teacher" placeholder="exactly as recorded" onSearch={setTeacher} testId="teacher-filter" />
        </div>
        <ErrorMessage error={error} context="Loading the demonstrations" />
        {items === null ? (
          loading ? (
            <p className="muted">Loading…</p>
          ) : null
        ) : items.length === 0 && (q || teacher) ? (
          <p className="muted" data-testid="demonstration-none">
            No demonstration matches.
          </p>
        ) : (
          <DemonstrationList demonstrations={items} />
        )}
        <LoadMore nextCursor={nextCursor} loading={loading} onLoadMore={loadMore} />
      </section>
      <UploadForm projectId={projectId} onUploaded={prepend} />
      <ExportMenu scope="project" id={projectId} />
      <FrameGrammarEditor projectId={projectId} />
      <MembersPanel projectId={projectId} />
    </div>
  );
}
