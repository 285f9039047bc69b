import { Fragment, useCallback } from 'react';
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
import { methods } from '../methods';
import './projects.css';

export function ProjectPage({ projectId }: { projectId: string }) {
  const { data: project, error: projectError } = useLoaded<Project>(() => api.getProject(projectId), [projectId]);

  const fetchPage = useCallback((cursor: string | null) => api.listDemonstrations(projectId, { cursor }), [projectId]);
  const { items, nextCursor, loading, error, loadMore, prepend } = usePaged(fetchPage);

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
        <ErrorMessage error={error} context="Loading the demonstrations" />
        {items === null ? loading ? <p className="muted">Loading…</p> : null : <DemonstrationList demonstrations={items} />}
        <LoadMore nextCursor={nextCursor} loading={loading} onLoadMore={loadMore} />
      </section>
      <UploadForm projectId={projectId} onUploaded={prepend} />
      <ExportMenu scope="project" id={projectId} />
      <FrameGrammarEditor projectId={projectId} />
      <MembersPanel projectId={projectId} />
    </div>
  );
}
