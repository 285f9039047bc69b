import { StrictMode } from 'react';
import { createRoot } from 'react-dom/client';
// The base styles first: each feature's own (imported by its modules) come after them.
import './styles.css';
import { App } from './App';

const root = document.getElementById('root');
if (!root) throw new Error('index.html has no #root');
createRoot(root).render(
  <StrictMode>
    <App />
  </StrictMode>,
);
