import { Link } from 'react-router-dom';
import type { Project } from '../../api/client';
import { plural } from '../../shared/format';

export function ProjectList({ projects }: { projects: Project[] }) {
  if (projects.length === 0) return <p className="muted">No projects yet.</p>;
  return (
    <ul className="project-list" data-testid="project-list">
      {projects.map((p) => (
        <li key={p.id} className="card" data-testid="project-item" data-project-id={p.id}>
          <Link to={`/projects/${encodeURIComponent(p.id)}`} className="project-name">
            {p.name}
          </Link>
          {p.description ? <p className="description">{p.description}</p> : null}
          <p className="muted" data-testid="project-demonstration-count">
            {plural(p.demonstration_count, 'demonstration')}
          </p>
        </li>
      ))}
    </ul>
  );
}
