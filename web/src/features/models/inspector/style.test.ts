// @vitest-environment jsdom
import { afterEach, describe, expect, it } from 'vitest';
import { graphColours, graphStyle } from './style';

afterEach(() => {
  document.documentElement.removeAttribute('style');
});

const block = (selector: string) => {
  const found = graphStyle().find((b) => b.selector === selector);
  return found && 'style' in found ? found.style : undefined;
};

describe('the graph stylesheet', () => {
  it('has the light colours where no style sheet gives the variables', () => {
    expect(block('node')).toMatchObject({ color: '#1d2330', 'background-color': '#ffffff', 'border-color': '#5d6675' });
    expect(block('node.and')).toMatchObject({ 'background-color': '#e8eefc', 'border-color': '#2857c5' });
    expect(block('edge.changed')).toMatchObject({ 'line-color': '#d26a00', color: '#a34f00' });
    expect(graphColours().canvas).toBe('#ffffff');
  });

  it("takes the variables' values when they are set (the dark scheme's)", () => {
    document.documentElement.style.setProperty('--graph-and-bg', '#24304a');
    document.documentElement.style.setProperty('--fg', '#e6e9ef');
    expect(block('node.and')).toMatchObject({ 'background-color': '#24304a' });
    expect(block('node')).toMatchObject({ color: '#e6e9ef' });
  });
});
