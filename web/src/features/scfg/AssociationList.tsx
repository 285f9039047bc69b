import { type Association } from './api';
// What recognition taught the studio about objects: each colour of object
// with the action it was most often handled by, as a sentence ("the blue
// object goes into the box gently — PLACE (4 of 5)"), the paper's goal
// association (Fig. 1) made readable.

export function AssociationList({ associations }: { associations: Association[] }) {
  if (associations.length === 0) {
    return (
      <p className="muted" data-testid="associations-empty">
        Nothing learned yet: run recognition over demonstrations with a detectors stream
      </p>
    );
  }
  return (
    <ul className="scfg-associations" aria-label="Learned associations">
      {associations.map((a) => (
        <li key={`${a.colour}-${a.action}`} data-testid="association" data-colour={a.colour} data-action={a.action}>
          {/* The colour names come from the object tracker; CSS ignores one it does not know. */}
          <span className="swatch" style={{ background: a.colour }} aria-hidden="true" />
          {a.sentence} — {a.action} ({a.count} of {a.total})
        </li>
      ))}
    </ul>
  );
}
