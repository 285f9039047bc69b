import { ApiError } from '../api/client';

/** A sentence a person can act on: the server's detail plus where (field, line, column). */
export function describeError(error: unknown): string {
  if (error instanceof ApiError) {
    if (error.status === 401) return `Sign in again: ${error.message}`;
    if (error.status === 403) return `Not allowed: ${error.message}`;
    const p = error.problem;
    const where: string[] = [];
    if (p?.field) where.push(`field ${p.field}`);
    if (p?.line != null) where.push(p.column != null ? `line ${p.line}, column ${p.column}` : `line ${p.line}`);
    return where.length ? `${error.message} (${where.join('; ')})` : error.message;
  }
  if (error instanceof Error) return error.message;
  return String(error);
}
