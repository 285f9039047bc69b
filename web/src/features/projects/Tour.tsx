// A first visit's short tour of the sample: where to look, in the order a
// teacher would go, each step a link. "Got it" puts it away for good (in this
// browser); it never covers the page.
import { useState } from 'react';
import { Link } from 'react-router-dom';
import type { Project } from '../../api/client';

const KEY = 'taskstudio.tourDone';

function done(): boolean {
  try {
    return localStorage.getItem(KEY) === 'yes';
  } catch {
    return false;
  }
}

export function Tour({ projects }: { projects: Project[] }) {
  const [hidden, setHidden] = useState(done);
  const sample = projects.find((p) => /^sample/i.test(p.name));
  if (hidden || !sample) return null;
  const at = `/projects/${encodeURIComponent(sample.id)}`;
  const dismiss = () => {
    setHidden(true);
    try {
      localStorage.setItem(KEY, 'yes');
    } catch {
      // private mode: shown again on the next visit
    }
  };
  return (
    <section className="card tour" aria-labelledby="tour-heading" data-testid="tour">
      <h2 id="tour-heading">A first look, with the sample</h2>
      <ol>
        <li>
          <Link to={at}>Open the sample</Link> (“{sample.name}”) and one of its demonstrations: the video, what the teacher
          said, and the timeline that aligns them.
        </li>
        <li>
          On its <Link to={`${at}/models`}>models page</Link>, learn an And-Or graph from the demonstrations, then open it to
          see the task the studio induced.
        </li>
        <li>Back on a demonstration, parse it with that model, then correct the reading in a dialogue: answer in plain words.</li>
        <li>Learn again from the corrections, and compare the two versions on the models page.</li>
      </ol>
      <button type="button" data-testid="tour-done" onClick={dismiss}>
        Got it
      </button>
    </section>
  );
}
