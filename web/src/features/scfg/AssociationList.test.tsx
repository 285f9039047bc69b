// @vitest-environment jsdom
import { cleanup, render, screen } from '@testing-library/react';
import { afterEach, describe, expect, it } from 'vitest';
import { AssociationList } from './AssociationList';

afterEach(cleanup);

describe('AssociationList', () => {
  it('prints each sentence with its action and how often', () => {
    render(
      <AssociationList
        associations={[
          { colour: 'blue', action: 'PLACE', count: 4, total: 5, sentence: 'the blue object goes into the box gently' },
          { colour: 'red', action: 'DROP', count: 3, total: 3, sentence: 'the red object is dropped into the box' },
        ]}
      />,
    );
    const items = screen.getAllByTestId('association');
    expect(items.map((i) => i.textContent)).toEqual([
      'the blue object goes into the box gently — PLACE (4 of 5)',
      'the red object is dropped into the box — DROP (3 of 3)',
    ]);
    expect(items[0]?.closest('ul')).not.toBeNull();
  });

  it('says how to learn something when nothing is learned', () => {
    render(<AssociationList associations={[]} />);
    expect(screen.getByTestId('associations-empty').textContent).toBe(
      'Nothing learned yet: run recognition over demonstrations with a detectors stream',
    );
    expect(screen.queryByTestId('association')).toBeNull();
  });
});
