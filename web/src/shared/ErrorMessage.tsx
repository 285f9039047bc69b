import { describeError } from './errors';

interface Props {
  error: unknown;
  /** What was being done, e.g. "Uploading the video". */
  context?: string;
  testId?: string;
}

export function ErrorMessage({ error, context, testId = 'error' }: Props) {
  if (error === null || error === undefined) return null;
  return (
    <p className="error" role="alert" data-testid={testId}>
      {context ? `${context} failed: ` : ''}
      {describeError(error)}
    </p>
  );
}
