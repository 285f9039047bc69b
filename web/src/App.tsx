import { lazy, Suspense, type ReactNode } from 'react';
import { BrowserRouter, Link, Route, Routes, useParams } from 'react-router-dom';
import { AccountGate } from './features/account/AccountGate';
import { DemonstrationPage } from './features/demonstration/DemonstrationPage';
import { ModelsPage } from './features/models/ModelsPage';
import { NotFoundPage } from './shared/NotFoundPage';
import { ProjectPage } from './features/projects/ProjectPage';
import { ProjectsPage } from './features/projects/ProjectsPage';
import type { ProjectPageEntry } from './features/method';
import { methods } from './features/methods';

// The pages take their id as a prop and are keyed by it, so moving between two
// projects starts from a clean state.
function ProjectRoute() {
  const { id } = useParams();
  return id ? <ProjectPage key={id} projectId={id} /> : <NotFoundPage />;
}

// The inspector and the compare page draw with Cytoscape: loaded on first use, in their own chunks.
const ModelInspectorPage = lazy(() => import('./features/models/ModelInspectorPage').then((m) => ({ default: m.ModelInspectorPage })));
const ModelComparePage = lazy(() => import('./features/models/ModelComparePage').then((m) => ({ default: m.ModelComparePage })));

function Lazy({ children }: { children: ReactNode }) {
  return <Suspense fallback={<p className="muted">Loading the inspector…</p>}>{children}</Suspense>;
}

function ModelsRoute() {
  const { id } = useParams();
  return id ? <ModelsPage key={id} projectId={id} /> : <NotFoundPage />;
}

function ModelRoute() {
  const { id } = useParams();
  return id ? (
    <Lazy>
      <ModelInspectorPage key={id} modelId={id} />
    </Lazy>
  ) : (
    <NotFoundPage />
  );
}

function CompareRoute() {
  const { id, other } = useParams();
  return id && other ? (
    <Lazy>
      <ModelComparePage key={`${id}/${other}`} modelId={id} otherId={other} />
    </Lazy>
  ) : (
    <NotFoundPage />
  );
}

// A method's page of a project (the registry lists them).
function MethodProjectRoute({ Page }: { Page: ProjectPageEntry['Page'] }) {
  const { id } = useParams();
  return id ? <Page key={id} projectId={id} /> : <NotFoundPage />;
}

function DemonstrationRoute() {
  const { id } = useParams();
  return id ? <DemonstrationPage key={id} demonstrationId={id} /> : <NotFoundPage />;
}

export function App() {
  return (
    <BrowserRouter>
      <AccountGate
        header={(account) => (
          <header className="top">
            <Link to="/" className="brand">
              taskstudio
            </Link>
            {account}
          </header>
        )}
      >
        <Routes>
          <Route path="/" element={<ProjectsPage />} />
          <Route path="/projects/:id" element={<ProjectRoute />} />
          <Route path="/projects/:id/models" element={<ModelsRoute />} />
          {methods.flatMap((m) => m.projectPages).map((p) => (
            <Route key={p.path} path={`/projects/:id/${p.path}`} element={<MethodProjectRoute Page={p.Page} />} />
          ))}
          <Route path="/models/:id" element={<ModelRoute />} />
          <Route path="/models/:id/compare/:other" element={<CompareRoute />} />
          <Route path="/demonstrations/:id" element={<DemonstrationRoute />} />
          <Route path="*" element={<NotFoundPage />} />
        </Routes>
      </AccountGate>
    </BrowserRouter>
  );
}
