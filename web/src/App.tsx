import { BrowserRouter, Link, Route, Routes, useParams } from 'react-router-dom';
import { TeacherName } from './components/TeacherName';
import { DemonstrationPage } from './pages/DemonstrationPage';
import { NotFoundPage } from './pages/NotFoundPage';
import { ProjectPage } from './pages/ProjectPage';
import { ProjectsPage } from './pages/ProjectsPage';

// The pages take their id as a prop and are keyed by it, so moving between two
// projects starts from a clean state.
function ProjectRoute() {
  const { id } = useParams();
  return id ? <ProjectPage key={id} projectId={id} /> : <NotFoundPage />;
}

function DemonstrationRoute() {
  const { id } = useParams();
  return id ? <DemonstrationPage key={id} demonstrationId={id} /> : <NotFoundPage />;
}

export function App() {
  return (
    <BrowserRouter>
      <header className="top">
        <Link to="/" className="brand">
          taskstudio
        </Link>
        <TeacherName />
      </header>
      <main>
        <Routes>
          <Route path="/" element={<ProjectsPage />} />
          <Route path="/projects/:id" element={<ProjectRoute />} />
          <Route path="/demonstrations/:id" element={<DemonstrationRoute />} />
          <Route path="*" element={<NotFoundPage />} />
        </Routes>
      </main>
    </BrowserRouter>
  );
}
