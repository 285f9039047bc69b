// @vitest-environment jsdom
import { cleanup, fireEvent, render, screen } from '@testing-library/react';
import { afterEach, describe, expect, it } from 'vitest';
import { api } from '../api/client';
import { TeacherName } from './TeacherName';

afterEach(() => {
  cleanup();
  localStorage.clear();
  api.actor = null;
});

describe('the teacher name', () => {
  it('is sent as the actor and kept in this browser', () => {
    render(<TeacherName />);
    fireEvent.change(screen.getByTestId('teacher-name'), { target: { value: ' Ana ' } });
    expect(api.actor).toBe('Ana');
    expect(localStorage.getItem('taskstudio.teacher')).toBe('Ana');
    cleanup();
    render(<TeacherName />);
    expect(screen.getByTestId<HTMLInputElement>('teacher-name').value).toBe('Ana');
    fireEvent.change(screen.getByTestId('teacher-name'), { target: { value: '  ' } });
    expect(api.actor).toBeNull();
  });
});
