// @vitest-environment jsdom
import { cleanup, fireEvent, render, screen } from '@testing-library/react';
import { afterEach, describe, expect, it } from 'vitest';
import { CellMap, type CellPca } from './CellMap';

const point = (x: number, y: number, words: string, kind: string) => ({ x, y, words, kind, arrangement: 'red-blue', posture: 'DD' });
const bellPoint = (x: number, words: string, kind: string, action: string) => ({ x, y: 0, words, kind, arrangement: 'red-green-blue', posture: 'home', action });

const pca: CellPca = {
  variance: [2, 1],
  points: [point(0, 0, 'red up true', 'one'), point(1, 1, 'red and blue up true', 'and'), point(2, 0, 'blue down false', 'one')],
};

afterEach(cleanup);

describe('CellMap', () => {
  it('draws every point and colours them by the part picked', () => {
    render(<CellMap pca={pca} />);
    expect(screen.getByTestId('cell-map').querySelectorAll('circle')).toHaveLength(3);
    const legend = () => [...document.querySelectorAll('.cell-map-legend > span')].map((s) => s.textContent.trim());
    expect(legend()).toEqual(['down false', 'up true']);
    fireEvent.change(screen.getByTestId('cell-map-part'), { target: { value: 'kind' } });
    expect(legend()).toEqual(['and', 'one']);
    // A point says which instruction it is.
    expect(screen.getByTestId('cell-map').querySelector('title')?.textContent).toBe('red up true (red-blue, DD)');
  });

  it("reads a bell model's instructions as verb, objective, adverb, and offers the action taken", () => {
    const bell: CellPca = {
      variance: [2, 1],
      points: [
        bellPoint(0, 'hit red slowly', 'one', 'left hand → left bell'),
        bellPoint(1, 'hit red or blue slowly', 'or', 'right hand → right bell'),
        bellPoint(2, 'point not green quickly', 'not', 'missed'),
      ],
    };
    render(<CellMap pca={bell} />);
    const legend = () => [...document.querySelectorAll('.cell-map-legend > span')].map((s) => s.textContent.trim());
    expect(legend()).toEqual(['hit slowly', 'point quickly']);
    fireEvent.change(screen.getByTestId('cell-map-part'), { target: { value: 'objective' } });
    expect(legend()).toEqual(['not green', 'red', 'red or blue']);
    fireEvent.change(screen.getByTestId('cell-map-part'), { target: { value: 'action' } });
    expect(legend()).toEqual(['left hand → left bell', 'missed', 'right hand → right bell']);
    expect(screen.getByTestId('cell-map').querySelector('title')?.textContent).toBe('hit red slowly (red-green-blue, left hand → left bell)');
  });

  it("reads older flag models' points, which call the arrangement flags", () => {
    const old = { x: 0, y: 0, words: 'red up true', kind: 'one', flags: 'blue-red', posture: 'UD' } as unknown as CellPca['points'][number];
    render(<CellMap pca={{ variance: [1, 1], points: [old] }} />);
    expect(screen.getByTestId('cell-map').querySelector('title')?.textContent).toBe('red up true (blue-red, UD)');
  });
});
