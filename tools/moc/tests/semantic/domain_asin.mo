model DomainAsin
  output Real y;
equation
  y = 2 * asin(-1.5);
end DomainAsin;
