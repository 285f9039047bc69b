// A search field for a list: what the teacher types, passed on a moment
// after typing stops (so a list is not fetched again on every key).
import { useEffect, useId, useState } from 'react';

interface Props {
  label: string;
  placeholder?: string;
  onSearch: (q: string) => void;
  testId?: string;
  /** How long typing must stop before the search runs. */
  delayMs?: number;
}

export function SearchBox({ label, placeholder, onSearch, testId = 'search', delayMs = 250 }: Props) {
  const id = useId();
  const [text, setText] = useState('');
  useEffect(() => {
    const timer = setTimeout(() => {
      onSearch(text.trim());
    }, delayMs);
    return () => {
      clearTimeout(timer);
    };
  }, [text, delayMs, onSearch]);
  return (
    <div className="search-box">
      <label htmlFor={id}>{label}</label>{' '}
      <input
        id={id}
        type="search"
        value={text}
        placeholder={placeholder}
        data-testid={testId}
        onChange={(e) => {
          setText(e.target.value);
        }}
      />
    </div>
  );
}
